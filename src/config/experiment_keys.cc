#include "sigel/config/experiment_keys.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "sigel/config/experiment.h"

namespace sigel::config {

namespace {

using enum KeyType;

// the one table of keys; tests/config/experiment_keys_test.cc holds it equal to the parser's
constexpr std::array kKeys = {
    KeyDoc{"", "name", kString, "", "the experiment's name; also the default output folder out/NAME", ""},
    KeyDoc{"", "seed", kInteger, "", "seed of every run's random streams", ""},
    KeyDoc{"", "runs", kInteger, "", "independent evolutions, 1..10000", ""},
    KeyDoc{"robot", "model", kString, "",
           "built-in robot name, or a path to an MJCF (.xml), URDF or SIGEL 1.3 (.rrb) file", ""},
    KeyDoc{"robot", "lock_joints", kStringList, "", "joints held at their start angle (e.g. a stiff leg)", ""},
    KeyDoc{"robot", "torso", kString, "", "the measured body; empty = the robot's root body", ""},
    KeyDoc{"robot", "keyframe", kString, "", "start pose; empty = the keyframe \"home\" if any, else qpos0", ""},
    KeyDoc{"robot", "settle_time", kNumber, "s", "idle simulation until at rest before the start, [0, 600]; 0 = off",
           ""},
    KeyDoc{"robot", "sense_orientation", kBoolean, "", "add torso pitch and roll sensor channels", ""},
    KeyDoc{"robot", "sense_contacts", kBoolean, "", "add one ground-contact channel per foot", ""},
    KeyDoc{"robot", "add_actuators", kString, "", "what a model without actuators gets on every hinge and slide joint",
           "torque position"},
    KeyDoc{"robot", "motor_torque", kNumber, "N·m", "force limit of the added actuators (N for slides); 0 = automatic",
           ""},
    KeyDoc{"simulation", "timestep", kNumber, "s", "physics step, (0, 0.1]; also the controller's budget per step", ""},
    KeyDoc{"simulation", "duration", kNumber, "s", "simulated time per evaluation", ""},
    KeyDoc{"simulation", "max_wall_seconds", kNumber, "s",
           "wall-clock limit of one evaluation, [0, 86400]; 0 = none (a limit makes results depend on the machine)",
           ""},
    KeyDoc{"controller", "registers", kInteger, "", "number of registers, 1..32", ""},
    KeyDoc{"controller", "register_bits", kInteger, "bit", "register width, 1..16", ""},
    KeyDoc{"controller", "max_delay_ms", kInteger, "ms", "longest wait of one DELAY", ""},
    KeyDoc{"controller", "instruction_time", kNumber, "s", "duration of one instruction", ""},
    KeyDoc{"controller", "move_time", kNumber, "s", "duration of MOVE; a force command lasts this long", ""},
    KeyDoc{"controller", "compat", kString, "", "semantics: sigel's own, or SIGEL 1.3's where they differ (docs/vm.md)",
           "none sigel-1.3"},
    KeyDoc{"controller", "durations", kDurations, "s",
           "an instruction's own duration, as SIGEL gives each command its own; absent = instruction_time (move_time "
           "for MOVE)",
           "ADD SUB MUL DIV MOD COPY LOAD CMP JMP DELAY NOP SENSE MOVE MAX MIN"},
    KeyDoc{"controller", "instructions", kWeights, "",
           "relative weight of each instruction in random programs; absent = not allowed",
           "ADD SUB MUL DIV MOD COPY LOAD CMP JMP DELAY NOP SENSE MOVE MAX MIN"},
    KeyDoc{"evolution", "population", kInteger, "", "individuals per run", ""},
    KeyDoc{"evolution", "generations", kInteger, "", "generations per run", ""},
    KeyDoc{"evolution", "tournaments_per_generation", kNumber, "",
           "tournaments per generation, as a share of the population", ""},
    KeyDoc{"evolution", "min_length", kInteger, "lines", "shortest program", ""},
    KeyDoc{"evolution", "max_length", kInteger, "lines", "longest program", ""},
    KeyDoc{"evolution", "reproduction", kInteger, "", "relative weight of reproduction", ""},
    KeyDoc{"evolution", "mutation", kInteger, "", "relative weight of mutation", ""},
    KeyDoc{"evolution", "crossover", kInteger, "", "relative weight of crossover", ""},
    KeyDoc{"evolution", "segment_swap", kNumber, "", "share of crossovers done as SIGEL's segment swap, [0, 1]", ""},
    KeyDoc{"evolution", "cache_entries", kInteger, "", "evaluation cache per run; 0 = off", ""},
    KeyDoc{"fitness", "function", kString, "", "what is rewarded (docs/simulation.md)",
           "nice_walking distance real_speed force adaptive"},
    KeyDoc{"fitness", "height_band", kNumber, "m", "allowed torso height change before an episode counts as a fall",
           ""},
    KeyDoc{"init", "import", kString, "", "a program file, a folder of them, or a run's output folder", ""},
    KeyDoc{"init", "import_fraction", kNumber, "", "share of the initial population imported, [0, 1]", ""},
};

}  // namespace

std::string_view KeyTypeName(KeyType t) {
  switch (t) {
    case kString:
      return "string";
    case kInteger:
      return "integer";
    case kNumber:
      return "number";
    case kBoolean:
      return "boolean";
    case kStringList:
      return "string_list";
    case kWeights:
      return "weights";
    case kDurations:
      return "durations";
  }
  return "string";
}

std::span<const KeyDoc> ExperimentKeys() { return kKeys; }

std::vector<std::pair<std::string, std::string>> ExperimentDefaults() { return ExperimentParameters(Experiment{}); }

}  // namespace sigel::config
