#include "sigel/config/experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml.hpp>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "sigel/vm/opcode.h"

namespace sigel::config {

namespace {

// one TOML table: typed reads that name the key and line on error, and a check for unknown keys
// the integer keys' ranges: read with the key's line, and checked again by Validate, which also
// sees the command line's overrides
struct IntRange {
  std::int64_t lo, hi;
};
constexpr IntRange kRuns{1, 10'000};
constexpr IntRange kPopulation{2, 1'000'000};
constexpr IntRange kGenerations{0, 10'000'000};
constexpr IntRange kLength{1, 100'000};
constexpr IntRange kWeight{0, 1'000'000};
constexpr IntRange kCacheEntries{0, 100'000'000};
// memory: every slot's program at its longest (6 bytes a line, a few copies while breeding)
constexpr std::int64_t kMaxPopulationLines = 100'000'000;
// time: physics steps of one evaluation
constexpr double kMaxStepsPerEpisode = 50'000'000;
constexpr double kMinTimestep = 1e-5;

class Table {
 public:
  Table(const toml::value* value, std::string prefix, const std::string& source)
      : value_(value), prefix_(std::move(prefix)), source_(source) {}

  bool Has(const std::string& key) const { return value_ != nullptr && value_->contains(key); }

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    int line = 0;
    if (Has(key)) line = static_cast<int>(value_->at(key).location().line());
    const std::string where = line > 0 ? fmt::format("{}:{}", source_, line) : source_;
    throw InputError(fmt::format("{}: {}{}: {}", where, prefix_, key, message));
  }

  void Read(const std::string& key, std::string& out) {
    if (!Take(key)) return;
    const toml::value& v = value_->at(key);
    if (!v.is_string()) Fail(key, "expected a string");
    out = v.as_string().str;
  }
  void Read(const std::string& key, bool& out) {
    if (!Take(key)) return;
    const toml::value& v = value_->at(key);
    if (!v.is_boolean()) Fail(key, "expected true or false");
    out = v.as_boolean();
  }
  void Read(const std::string& key, double& out) {
    if (!Take(key)) return;
    const toml::value& v = value_->at(key);
    if (v.is_floating()) {
      out = v.as_floating();
    } else if (v.is_integer()) {
      out = static_cast<double>(v.as_integer());
    } else {
      Fail(key, "expected a number");
    }
    if (!std::isfinite(out)) Fail(key, "must be finite");
  }
  void Read(const std::string& key, std::int64_t& out, std::int64_t lo, std::int64_t hi) {
    if (!Take(key)) return;
    const toml::value& v = value_->at(key);
    if (!v.is_integer()) Fail(key, "expected an integer");
    out = v.as_integer();
    if (out < lo || out > hi) Fail(key, fmt::format("= {}: must be in {}..{}", out, lo, hi));
  }
  void Read(const std::string& key, int& out, int lo, int hi) {
    std::int64_t wide = out;
    Read(key, wide, lo, hi);
    out = static_cast<int>(wide);
  }
  void Read(const std::string& key, int& out, IntRange r) {
    Read(key, out, static_cast<int>(r.lo), static_cast<int>(r.hi));
  }
  void Read(const std::string& key, std::vector<std::string>& out) {
    if (!Take(key)) return;
    const toml::value& v = value_->at(key);
    if (!v.is_array()) Fail(key, "expected an array of strings");
    out.clear();
    for (const toml::value& item : v.as_array()) {
      if (!item.is_string()) Fail(key, "expected an array of strings");
      out.push_back(item.as_string().str);
    }
  }
  Table Sub(const std::string& key) {
    if (!Take(key)) return {nullptr, prefix_ + key + ".", source_};
    const toml::value& v = value_->at(key);
    if (!v.is_table()) Fail(key, "expected a table");
    return {&v, prefix_ + key + ".", source_};
  }
  // every key of the table, for tables whose keys are data (instruction weights)
  std::vector<std::string> Keys() {
    std::vector<std::string> keys;
    if (value_ == nullptr) return keys;
    for (const auto& [k, v] : value_->as_table()) keys.push_back(k);
    return keys;
  }
  void RejectUnknown() const {
    if (value_ == nullptr) return;
    for (const auto& [k, v] : value_->as_table()) {
      if (taken_.count(k) == 0) Fail(k, "unknown key");
    }
  }

 private:
  bool Take(const std::string& key) {
    taken_.insert(key);
    return Has(key);
  }

  const toml::value* value_;
  std::string prefix_;
  const std::string& source_;
  std::set<std::string> taken_;
};

void ReadController(Table t, vm::ControllerDef& c) {
  t.Read("registers", c.registers, 1, vm::kMaxRegisters);
  t.Read("register_bits", c.register_bits, 1, vm::kMaxRegisterBits);
  t.Read("max_delay_ms", c.max_delay_ms, 0, 3'600'000);
  t.Read("instruction_time", c.instruction_time);
  t.Read("move_time", c.move_time);
  std::string compat{vm::CompatName(c.compat)};
  t.Read("compat", compat);
  const auto parsed = vm::ParseCompat(compat);
  if (!parsed) t.Fail("compat", fmt::format("\"{}\" is unknown; one of {}", compat, vm::CompatNames(", ")));
  c.compat = *parsed;
  if (t.Has("durations")) {
    Table durations = t.Sub("durations");
    std::set<vm::Opcode> seen;
    for (const std::string& key : durations.Keys()) {
      const auto op = vm::ParseMnemonic(key);
      if (!op) {
        durations.Fail(key, fmt::format("unknown instruction ({})", vm::MnemonicList()));
      }
      if (!seen.insert(*op).second) durations.Fail(key, fmt::format("{} is given twice", vm::Mnemonic(*op)));
      double& d = c.durations[static_cast<std::size_t>(vm::Index(*op))];
      durations.Read(key, d);
      if (!(d > 0.0)) durations.Fail(key, fmt::format("= {}: must be a duration in seconds above 0", d));
    }
  }
  if (t.Has("instructions")) {
    Table weights = t.Sub("instructions");
    c.language = vm::Language::Empty();
    std::set<vm::Opcode> seen;
    for (const std::string& key : weights.Keys()) {
      const auto op = vm::ParseMnemonic(key);
      if (!op) weights.Fail(key, fmt::format("unknown instruction ({})", vm::MnemonicList()));
      if (!seen.insert(*op).second) weights.Fail(key, fmt::format("{} is given twice", vm::Mnemonic(*op)));
      int w = 0;
      weights.Read(key, w, 0, 1'000'000);
      c.language.SetWeight(*op, static_cast<std::uint32_t>(w));
    }
  }
  t.RejectUnknown();
}

[[noreturn]] void Bad(const std::string& source, const std::string& key, const std::string& message) {
  throw InputError(fmt::format("{}: {}: {}", source, key, message));
}

}  // namespace

// The TOML reader recurses once per nested array or inline table: refuse deep nesting before
// it runs out of stack. A small lexer skips strings and comments, where brackets are text.
constexpr int kMaxNesting = 64;

void CheckNesting(const std::string& text, const std::string& source) {
  int depth = 0;
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = multi ? std::string(3, c) : std::string(1, c);
      i += close.size();
      while (i < text.size() && text.compare(i, close.size(), close) != 0) {
        if (text[i] == '\n') ++line;
        if (c == '"' && text[i] == '\\') ++i;  // an escape: the next character is text
        ++i;
      }
      i += close.size() - 1;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting) {
        throw InputError(
            fmt::format("{}:{}: arrays and tables nested deeper than {} levels", source, line, kMaxNesting));
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

Experiment ParseExperiment(const std::string& text, const std::string& source) {
  CheckNesting(text, source);
  toml::value root;
  try {
    std::istringstream in(text);
    root = toml::parse(in, source);
  } catch (const toml::syntax_error& e) {
    throw InputError(fmt::format("{}: TOML syntax error: {}", source, e.what()));
  }
  Experiment e;
  Table top(&root, "", source);
  top.Read("name", e.name);
  std::int64_t seed = 1;
  top.Read("seed", seed, 0, std::numeric_limits<std::int64_t>::max());
  e.seed = static_cast<std::uint64_t>(seed);  // Validate refuses INT64_MAX, an overflowed literal
  top.Read("runs", e.runs, kRuns);

  Table robot = top.Sub("robot");
  robot.Read("model", e.robot.model);
  robot.Read("lock_joints", e.robot.lock_joints);
  robot.Read("torso", e.robot.torso);
  robot.Read("keyframe", e.robot.keyframe);
  robot.Read("settle_time", e.robot.settle_time);
  robot.Read("sense_orientation", e.robot.sense_orientation);
  robot.Read("sense_contacts", e.robot.sense_contacts);
  std::string added{sim::AddedActuatorsName(e.robot.add_actuators)};
  robot.Read("add_actuators", added);
  try {
    e.robot.add_actuators = sim::ParseAddedActuators(added);
  } catch (const InputError&) {
    robot.Fail("add_actuators", fmt::format("\"{}\" is unknown; one of torque, position", added));
  }
  robot.Read("motor_torque", e.robot.motor_torque);
  robot.RejectUnknown();

  Table simulation = top.Sub("simulation");
  simulation.Read("timestep", e.simulation.timestep);
  simulation.Read("duration", e.simulation.duration);
  simulation.Read("max_wall_seconds", e.simulation.max_wall_seconds);
  simulation.RejectUnknown();

  ReadController(top.Sub("controller"), e.controller);

  Table evolution = top.Sub("evolution");
  evolution.Read("population", e.evolution.population, kPopulation);
  evolution.Read("generations", e.evolution.generations, kGenerations);
  evolution.Read("tournaments_per_generation", e.evolution.tournaments_per_generation);
  evolution.Read("min_length", e.evolution.min_length, kLength);
  evolution.Read("max_length", e.evolution.max_length, kLength);
  evolution.Read("reproduction", e.evolution.reproduction, kWeight);
  evolution.Read("mutation", e.evolution.mutation, kWeight);
  evolution.Read("crossover", e.evolution.crossover, kWeight);
  evolution.Read("segment_swap", e.evolution.segment_swap);
  evolution.Read("cache_entries", e.cache_entries, kCacheEntries);
  evolution.RejectUnknown();

  Table fitness = top.Sub("fitness");
  std::string function{sim::FitnessName(e.fitness.function)};
  fitness.Read("function", function);
  try {
    e.fitness.function = sim::ParseFitnessName(function);
  } catch (const InputError&) {
    fitness.Fail(
        "function",
        fmt::format("\"{}\" is unknown; one of nice_walking, distance, real_speed, force, adaptive", function));
  }
  fitness.Read("height_band", e.fitness.height_band);
  fitness.RejectUnknown();

  Table init = top.Sub("init");
  init.Read("import", e.init.import);
  init.Read("import_fraction", e.init.import_fraction);
  init.RejectUnknown();
  top.RejectUnknown();

  Validate(e, source);
  return e;
}

void Validate(const Experiment& e, const std::string& source) {
  if (e.seed > kMaxSeed) {
    Bad(source, "seed",
        fmt::format("= {}: must be in 0..{} (TOML integers are 64-bit; larger ones read as {})", e.seed, kMaxSeed,
                    kMaxSeed + 1));
  }
  if (e.name.empty()) Bad(source, "name", "must not be empty");
  // the default output folder is out/NAME: the name must stay one folder inside out/
  const bool control =
      std::any_of(e.name.begin(), e.name.end(), [](char c) { return static_cast<unsigned char>(c) < 32; });
  if (e.name == "." || e.name == ".." || e.name.find_first_of("/\\") != std::string::npos || control ||
      e.name.size() > 200) {
    Bad(source, "name",
        fmt::format("\"{}\" must be a plain folder name (no '/' or '\\', not '.' or '..', no control characters, at "
                    "most 200 characters): the output folder is out/NAME",
                    e.name));
  }
  if (e.robot.model.empty()) Bad(source, "robot.model", "must name a built-in robot or a model file");
  if (e.robot.motor_torque < 0.0) Bad(source, "robot.motor_torque", "must be 0 (automatic) or positive");
  if (!(e.robot.settle_time >= 0.0 && e.robot.settle_time <= sim::kMaxSettleTime)) {
    Bad(source, "robot.settle_time",
        fmt::format("= {}: must be in [0, {}] s (0 = no settling)", e.robot.settle_time, sim::kMaxSettleTime));
  }
  if (!(e.simulation.timestep >= kMinTimestep && e.simulation.timestep <= 0.1)) {
    Bad(source, "simulation.timestep",
        fmt::format("= {}: must be in [{}, 0.1] s", e.simulation.timestep, kMinTimestep));
  }
  if (!(e.simulation.duration > 0.0 && e.simulation.duration <= 1e5)) {
    Bad(source, "simulation.duration", fmt::format("= {}: must be in (0, 100000] s", e.simulation.duration));
  }
  if (!(e.simulation.max_wall_seconds >= 0.0 && e.simulation.max_wall_seconds <= 86400.0)) {
    Bad(source, "simulation.max_wall_seconds",
        fmt::format("= {}: must be in [0, 86400] s (0 = no limit)", e.simulation.max_wall_seconds));
  }
  if (e.simulation.duration / e.simulation.timestep > kMaxStepsPerEpisode) {
    Bad(source, "simulation.duration",
        fmt::format("= {} s at simulation.timestep = {} s is {:.4g} steps an evaluation; at most {:.0f}",
                    e.simulation.duration, e.simulation.timestep, e.simulation.duration / e.simulation.timestep,
                    kMaxStepsPerEpisode));
  }
  const auto range = [&source](const char* key, std::int64_t value, IntRange r) {
    if (value < r.lo || value > r.hi) Bad(source, key, fmt::format("= {}: must be in {}..{}", value, r.lo, r.hi));
  };
  range("runs", e.runs, kRuns);
  range("evolution.population", e.evolution.population, kPopulation);
  range("evolution.generations", e.evolution.generations, kGenerations);
  range("evolution.min_length", e.evolution.min_length, kLength);
  range("evolution.max_length", e.evolution.max_length, kLength);
  range("evolution.reproduction", e.evolution.reproduction, kWeight);
  range("evolution.mutation", e.evolution.mutation, kWeight);
  range("evolution.crossover", e.evolution.crossover, kWeight);
  range("evolution.cache_entries", e.cache_entries, kCacheEntries);
  if (static_cast<std::int64_t>(e.evolution.population) * e.evolution.max_length > kMaxPopulationLines) {
    Bad(source, "evolution.population",
        fmt::format("= {} with evolution.max_length = {} is {} program lines (up to {} MiB); at most {}",
                    e.evolution.population, e.evolution.max_length,
                    static_cast<std::int64_t>(e.evolution.population) * e.evolution.max_length,
                    static_cast<std::int64_t>(e.evolution.population) * e.evolution.max_length * 6 / (1 << 20),
                    kMaxPopulationLines));
  }
  try {
    vm::Validate(e.controller);
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: {}", source, error.what()));
  }
  const evo::EvolutionDef& v = e.evolution;
  if (!(v.tournaments_per_generation > 0.0 && v.tournaments_per_generation <= 1000.0)) {
    Bad(source, "evolution.tournaments_per_generation", "must be in (0, 1000]");
  }
  if (v.min_length > v.max_length) {
    Bad(source, "evolution.min_length",
        fmt::format("= {} exceeds evolution.max_length = {}", v.min_length, v.max_length));
  }
  if (v.reproduction + v.mutation + v.crossover == 0) {
    Bad(source, "evolution.reproduction", "reproduction, mutation and crossover weights are all 0");
  }
  if (v.crossover > 0 && v.population < 4) Bad(source, "evolution.population", "crossover needs at least 4");
  if (!(v.segment_swap >= 0.0 && v.segment_swap <= 1.0)) Bad(source, "evolution.segment_swap", "must be in [0, 1]");
  if (evo::TournamentsPerGeneration(v) < 1) {
    Bad(source, "evolution.tournaments_per_generation", "gives no tournament at this population size");
  }
  if (!(e.fitness.height_band > 0.0)) Bad(source, "fitness.height_band", "must be positive");
  if (!(e.init.import_fraction >= 0.0 && e.init.import_fraction <= 1.0)) {
    Bad(source, "init.import_fraction", "must be in [0, 1]");
  }
  if (e.init.import_fraction > 0.0 && e.init.import.empty()) {
    Bad(source, "init.import", "import_fraction is above 0 but nothing is imported");
  }
}

std::string FormatExperiment(const Experiment& e) {
  auto str = [](const std::string& v) { return toml::format(toml::value(v)); };
  std::string locks;
  for (const std::string& j : e.robot.lock_joints) locks += (locks.empty() ? "" : ", ") + str(j);
  std::string out;
  out += fmt::format("name = {}\nseed = {}\nruns = {}\n", str(e.name), e.seed, e.runs);
  out += fmt::format(
      "\n[robot]\nmodel = {}\nlock_joints = [{}]\ntorso = {}\nkeyframe = {}\nsettle_time = {}\n"
      "sense_orientation = {}\nsense_contacts = {}\nadd_actuators = {}\nmotor_torque = {}\n",
      str(e.robot.model), locks, str(e.robot.torso), str(e.robot.keyframe), e.robot.settle_time,
      e.robot.sense_orientation, e.robot.sense_contacts,
      str(std::string(sim::AddedActuatorsName(e.robot.add_actuators))), e.robot.motor_torque);
  out += fmt::format("\n[simulation]\ntimestep = {}\nduration = {}\nmax_wall_seconds = {}\n", e.simulation.timestep,
                     e.simulation.duration, e.simulation.max_wall_seconds);
  const vm::ControllerDef& c = e.controller;
  out += fmt::format(
      "\n[controller]\nregisters = {}\nregister_bits = {}\nmax_delay_ms = {}\ninstruction_time = {}\n"
      "move_time = {}\ncompat = {}\n\n[controller.durations]\n",
      c.registers, c.register_bits, c.max_delay_ms, c.instruction_time, c.move_time,
      str(std::string(vm::CompatName(c.compat))));
  for (vm::Opcode op : vm::kAllOpcodes) {
    const double d = c.durations[static_cast<std::size_t>(vm::Index(op))];
    if (d != 0.0) out += fmt::format("{} = {}\n", vm::Mnemonic(op), d);
  }
  out += "\n[controller.instructions]\n";
  for (vm::Opcode op : vm::kAllOpcodes) {
    if (c.language.Allows(op)) out += fmt::format("{} = {}\n", vm::Mnemonic(op), c.language.Weight(op));
  }
  const evo::EvolutionDef& v = e.evolution;
  out += fmt::format(
      "\n[evolution]\npopulation = {}\ngenerations = {}\ntournaments_per_generation = {}\nmin_length = {}\n"
      "max_length = {}\nreproduction = {}\nmutation = {}\ncrossover = {}\nsegment_swap = {}\ncache_entries = {}\n",
      v.population, v.generations, v.tournaments_per_generation, v.min_length, v.max_length, v.reproduction, v.mutation,
      v.crossover, v.segment_swap, e.cache_entries);
  out += fmt::format("\n[fitness]\nfunction = {}\nheight_band = {}\n",
                     str(std::string(sim::FitnessName(e.fitness.function))), e.fitness.height_band);
  out += fmt::format("\n[init]\nimport = {}\nimport_fraction = {}\n", str(e.init.import), e.init.import_fraction);
  return out;
}

Experiment LoadExperiment(const std::string& path) {
  Experiment e = ParseExperiment(ReadTextFile(path, "experiment"), path);
  // paths in the file are relative to it, and stored absolute: a resume from another folder
  // finds the same files
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  auto relative = [&](std::string& p) {
    if (!p.empty() && std::filesystem::path(p).is_relative()) p = (dir / p).lexically_normal().string();
  };
  if (e.robot.model.find('/') != std::string::npos || e.robot.model.find('.') != std::string::npos) {
    relative(e.robot.model);
  }
  relative(e.init.import);
  return e;
}

std::vector<std::pair<std::string, std::string>> ExperimentParameters(const Experiment& e) {
  std::istringstream in(FormatExperiment(e));
  const toml::value root = toml::parse(in, "<resolved experiment>");
  std::vector<std::pair<std::string, std::string>> out;
  // top-level keys first, then each table's, recursively; keys sorted within a table
  const auto walk = [&out](const auto& self, const toml::value& table, const std::string& prefix) -> void {
    std::vector<std::string> keys;
    for (const auto& [k, v] : table.as_table()) keys.push_back(k);
    std::sort(keys.begin(), keys.end());
    std::stable_partition(keys.begin(), keys.end(), [&table](const std::string& k) { return !table.at(k).is_table(); });
    for (const std::string& k : keys) {
      const toml::value& v = table.at(k);
      if (v.is_table()) {
        self(self, v, prefix + k + ".");
      } else {
        std::string text;
        if (v.is_string()) {
          text = v.as_string().str;
        } else if (v.is_floating()) {
          text = fmt::format("{}", v.as_floating());  // the shortest form that reads back the same
        } else {
          text = toml::format(v);
        }
        out.emplace_back(prefix + k, text);
      }
    }
  };
  walk(walk, root, "");
  return out;
}

}  // namespace sigel::config
