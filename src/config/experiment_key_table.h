// The one table of experiment keys, as an X-macro (MuJoCo's mjxmacro.h style): each row gives a
// key's section, name, the Experiment field it fills, unit, range (a KeyRange or kFree), the note
// on a special value, and what it means. Its type and choices follow from the field's C++ type.
// ExperimentKeys() (the documentation), ForEachKey (the parser, the formatter and the range
// checks) are both expanded from it, so they cannot disagree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sigel/config/experiment.h"
#include "sigel/config/experiment_keys.h"

namespace sigel::config::keys {

inline constexpr std::optional<KeyRange> kFree = std::nullopt;
constexpr std::optional<KeyRange> Ints(double lo, double hi) { return KeyRange{lo, hi, false, false}; }
constexpr std::optional<KeyRange> Closed(double lo, double hi) { return KeyRange{lo, hi, false, false}; }
constexpr std::optional<KeyRange> OpenClosed(double lo, double hi) { return KeyRange{lo, hi, true, false}; }
constexpr std::optional<KeyRange> AtLeast(double lo) {
  return KeyRange{lo, std::numeric_limits<double>::infinity(), false, true};
}
constexpr std::optional<KeyRange> Above(double lo) {
  return KeyRange{lo, std::numeric_limits<double>::infinity(), true, true};
}

// the largest seed: TOML integers are 64-bit signed
inline constexpr double kSeedMax = 9223372036854775807.0;
// the smallest time step: below it one evaluation is millions of steps
inline constexpr double kMinTimestep = 1e-5;
// the weight of one instruction or operator
inline constexpr double kMaxWeight = 1'000'000;

// X(section, key, field, unit, range, note, doc)
#define SIGEL_EXPERIMENT_KEYS(X, e)                                                                                  \
  X("", name, e.name, "", kFree, "", "the experiment's name; also the default output folder out/NAME")               \
  X("", seed, e.seed, "", Ints(0, kSeedMax), "", "seed of every run's random streams")                               \
  X("", runs, e.runs, "", Ints(1, 10'000), "", "independent evolutions")                                             \
  X("robot", model, e.robot.model, "", kFree, "",                                                                     \
    "built-in robot name, or a path to an MJCF (.xml), URDF or SIGEL 1.3 (.rrb) file")                              \
  X("robot", lock_joints, e.robot.lock_joints, "", kFree, "", "joints held at their start angle (e.g. a stiff leg)")  \
  X("robot", torso, e.robot.torso, "", kFree, "", "the measured body; empty = the robot's root body")                \
  X("robot", keyframe, e.robot.keyframe, "", kFree, "",                                                               \
    "start pose; empty = the keyframe \"home\" if any, else qpos0")                                                  \
  X("robot", settle_time, e.robot.settle_time, "s", Closed(0, sim::kMaxSettleTime), "0 = no settling",                       \
    "idle simulation until at rest before the start")                                                                \
  X("robot", sense_orientation, e.robot.sense_orientation, "", kFree, "", "add torso pitch and roll sensor channels") \
  X("robot", sense_contacts, e.robot.sense_contacts, "", kFree, "", "add one ground-contact channel per foot")        \
  X("robot", add_actuators, e.robot.add_actuators, "", kFree, "",                                                     \
    "what a model without actuators gets on every hinge and slide joint")                                            \
  X("robot", motor_torque, e.robot.motor_torque, "N·m", AtLeast(0), "0 = automatic",                                 \
    "force limit of the added actuators (N for slides)")                                                             \
  X("simulation", timestep, e.robot.timestep,       "s", Closed(kMinTimestep, 0.1), "",                               \
    "physics step; also the controller's budget per step")                                                           \
  X("simulation", duration, e.simulation.duration, "s", OpenClosed(0, 100'000), "", "simulated time per evaluation") \
  X("simulation", max_wall_seconds, e.simulation.max_wall_seconds, "s", Closed(0, 86'400), "0 = no limit",           \
    "wall-clock limit of one evaluation (a limit makes results depend on the machine)")                              \
  X("controller", registers, e.controller.registers, "", Ints(1, vm::kMaxRegisters), "", "number of registers")      \
  X("controller", register_bits, e.controller.register_bits, "bits", Ints(1, vm::kMaxRegisterBits), "",              \
    "register width")                                                                                                \
  X("controller", max_delay_ms, e.controller.max_delay_ms, "ms", Ints(0, 3'600'000), "", "longest wait of one DELAY") \
  X("controller", instruction_time, e.controller.instruction_time, "s", OpenClosed(0, vm::kMaxDurationSeconds), "",  \
    "duration of one instruction")                                                                                   \
  X("controller", move_time, e.controller.move_time, "s", OpenClosed(0, vm::kMaxDurationSeconds), "",                \
    "duration of MOVE; a force command lasts this long")                                                             \
  X("controller", compat, e.controller.compat, "", kFree, "",                                                         \
    "semantics: sigel's own, or SIGEL 1.3's where they differ (docs/vm.md)")                                         \
  X("controller", durations, e.controller.durations, "s", OpenClosed(0, vm::kMaxDurationSeconds),                    \
    "absent = instruction_time (move_time for MOVE)", "an instruction's own duration, as SIGEL gives each command its own") \
  X("controller", instructions, e.controller.language, "", Ints(0, kMaxWeight), "absent = not allowed",              \
    "relative weight of each instruction in random programs")                                                        \
  X("evolution", population, e.evolution.population, "", Ints(2, 1'000'000), "", "individuals per run")              \
  X("evolution", generations, e.evolution.generations, "", Ints(0, 10'000'000), "", "generations per run")           \
  X("evolution", tournaments_per_generation, e.evolution.tournaments_per_generation, "", OpenClosed(0, 1000), "",    \
    "tournaments per generation, as a share of the population")                                                      \
  X("evolution", min_length, e.evolution.min_length, "lines", Ints(1, 100'000), "", "shortest program")              \
  X("evolution", max_length, e.evolution.max_length, "lines", Ints(1, 100'000), "", "longest program")               \
  X("evolution", reproduction, e.evolution.reproduction, "", Ints(0, kMaxWeight), "", "relative weight of reproduction") \
  X("evolution", mutation, e.evolution.mutation, "", Ints(0, kMaxWeight), "", "relative weight of mutation")         \
  X("evolution", crossover, e.evolution.crossover, "", Ints(0, kMaxWeight), "", "relative weight of crossover")      \
  X("evolution", segment_swap, e.evolution.segment_swap, "", Closed(0, 1), "",                                       \
    "share of crossovers done as SIGEL's segment swap")                                                              \
  X("evolution", cache_entries, e.cache_entries, "", Ints(0, 100'000'000), "0 = off", "evaluation cache per run")    \
  X("fitness", function, e.fitness.function, "", kFree, "", "what is rewarded (docs/simulation.md)")                 \
  X("fitness", height_band, e.fitness.height_band, "m", Above(0), "",                                                \
    "allowed torso height change before an episode counts as a fall")                                                \
  X("init", import, e.init.import, "", kFree, "", "a program file, a folder of them, or a run's output folder")     \
  X("init", import_fraction, e.init.import_fraction, "", Closed(0, 1), "", "share of the initial population imported")

// --- what a field's C++ type makes of its key ---------------------------------------

using Durations = decltype(vm::ControllerDef::durations);

constexpr KeyType TypeOf(const std::string&) { return KeyType::kString; }
constexpr KeyType TypeOf(const std::vector<std::string>&) { return KeyType::kStringList; }
constexpr KeyType TypeOf(const int&) { return KeyType::kInteger; }
constexpr KeyType TypeOf(const std::uint64_t&) { return KeyType::kInteger; }
constexpr KeyType TypeOf(const double&) { return KeyType::kNumber; }
constexpr KeyType TypeOf(const bool&) { return KeyType::kBoolean; }
constexpr KeyType TypeOf(const Durations&) { return KeyType::kDurations; }
constexpr KeyType TypeOf(const vm::Language&) { return KeyType::kWeights; }
template <class E>
  requires std::is_enum_v<E>
constexpr KeyType TypeOf(const E&) {
  return KeyType::kString;
}

// the X-table of an enumeration a key holds: its values and their names, in order
constexpr const auto& TableOf(sim::AddedActuators) { return sim::kAddedActuators; }
constexpr const auto& TableOf(vm::Compat) { return vm::kCompats; }
constexpr const auto& TableOf(sim::FitnessFunction) { return sim::kFitnessFunctions; }

// space-separated choices of a field: enumeration names or instruction mnemonics
template <class T>
std::string ChoicesOf(const T& field) {
  if constexpr (std::is_enum_v<T>) {
    return TableOf(field).Join(" ");
  } else if constexpr (std::is_same_v<T, Durations> || std::is_same_v<T, vm::Language>) {
    return vm::MnemonicList();
  } else {
    return "";
  }
}

// f(const KeyDoc&, field&) for every key in table order; `e` an Experiment or a const one
template <class E, class F>
void ForEachKey(E& e, F&& f) {
  const std::span<const KeyDoc> table = ExperimentKeys();
  std::size_t i = 0;
#define SIGEL_VISIT_KEY(section, key, field, unit, range, note, doc) f(table[i++], field);
  SIGEL_EXPERIMENT_KEYS(SIGEL_VISIT_KEY, e)
#undef SIGEL_VISIT_KEY
}

}  // namespace sigel::config::keys
