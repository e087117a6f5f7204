#include "sigel/config/experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "sigel/config/toml_document.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/opcode.h"
#include "src/config/experiment_key_table.h"

namespace sigel::config {

namespace {

using keys::Durations;

// memory: every slot's program at its longest (6 bytes a line, a few copies while breeding)
constexpr std::int64_t kMaxPopulationLines = 100'000'000;
// time: physics steps of one evaluation
constexpr double kMaxStepsPerEpisode = 50'000'000;

[[noreturn]] void Fail(const std::string& key, const std::string& message) { throw InputError(ErrorSite::Key(key), message); }

// "= V: must be in RANGE (NOTE)"
std::string OutOfRange(const KeyDoc& k, const std::string& value) {
  const std::string note = k.note.empty() ? "" : fmt::format(" ({})", k.note);
  if (std::isinf(k.range->hi)) {
    return fmt::format("= {}: must be {} {}{}{}", value, k.range->lo_open ? "above" : "at least", k.range->lo,
                       k.unit.empty() ? "" : " ", k.unit) + note;
  }
  return fmt::format("= {}: must be in {}{}", value, k.RangeText(), note);
}

// --- reading values of the document into fields -----------------------------------------

// the keys read from a document and where they are: errors found later (Validate) name the line
class Reader {
 public:
  Reader(const TomlDocument& doc, const std::string& source) : doc_(doc), source_(source) {}

  // refuses keys and sections the table does not have, at their line
  void RejectUnknown() const {
    std::set<std::string> sections;
    std::set<std::string> known;
    for (const KeyDoc& k : ExperimentKeys()) {
      if (!k.section.empty()) sections.insert(std::string(k.section));
      known.insert(k.full());
    }
    const TomlValue root = doc_.root();
    for (std::size_t i = 0; i < root.size(); ++i) {
      const std::string key(root.key(i));
      if (sections.count(key) != 0 && root.value(i).is(TomlKind::kTable)) {
        const TomlValue table = root.value(i);
        for (std::size_t j = 0; j < table.size(); ++j) {
          const std::string full = key + "." + std::string(table.key(j));
          if (known.count(full) == 0) Throw(full, table.key_position(j), "unknown key");
        }
      } else if (sections.count(key) != 0) {
        Throw(key, root.key_position(i), "expected a table");
      } else if (known.count(key) == 0) {
        Throw(key, root.key_position(i), "unknown key");
      }
    }
  }

  template <class T>
  void Read(const KeyDoc& k, T& field) {
    std::optional<TomlValue> table = doc_.root();
    if (!k.section.empty()) table = doc_.root().find(k.section);
    if (!table) return;
    const auto index = table->find_index(k.key);
    if (!index) return;
    const std::string full = k.full();
    positions_[full] = table->key_position(*index);
    ReadValue(k, full, table->value(*index), field);
  }

  // the line of a key read, 0 if it was not in the document
  TomlPosition PositionOf(const std::string& key) const {
    const auto it = positions_.find(key);
    return it == positions_.end() ? TomlPosition{} : it->second;
  }

 private:
  [[noreturn]] void Throw(const std::string& key, TomlPosition p, const std::string& message) const {
    throw InputError({source_, key, p.line, p.column}, message);
  }
  [[noreturn]] void Throw(const std::string& key, TomlValue v, const std::string& message) const {
    const auto it = positions_.find(key);
    Throw(key, it != positions_.end() ? it->second : v.position(), message);
  }

  void ReadValue(const KeyDoc&, const std::string& key, TomlValue v, std::string& out) const {
    if (!v.is(TomlKind::kString)) Throw(key, v, "expected a string");
    out = std::string(v.as_string());
  }
  void ReadValue(const KeyDoc&, const std::string& key, TomlValue v, bool& out) const {
    if (!v.is(TomlKind::kBoolean)) Throw(key, v, "expected true or false");
    out = v.as_boolean();
  }
  void ReadValue(const KeyDoc&, const std::string& key, TomlValue v, double& out) const {
    if (v.is(TomlKind::kFloat)) {
      out = v.as_float();
    } else if (v.is(TomlKind::kInteger)) {
      out = static_cast<double>(v.as_integer());
    } else {
      Throw(key, v, "expected a number");
    }
    if (!std::isfinite(out)) Throw(key, v, "must be finite");
  }
  // an integer that does not fit the field is out of the key's range
  void ReadValue(const KeyDoc& k, const std::string& key, TomlValue v, int& out) const {
    if (!v.is(TomlKind::kInteger)) Throw(key, v, "expected an integer");
    const std::int64_t wide = v.as_integer();
    if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
      Throw(key, v, OutOfRange(k, std::to_string(wide)));
    }
    out = static_cast<int>(wide);
  }
  void ReadValue(const KeyDoc& k, const std::string& key, TomlValue v, std::uint64_t& out) const {
    if (!v.is(TomlKind::kInteger)) Throw(key, v, "expected an integer");
    if (v.as_integer() < 0) Throw(key, v, OutOfRange(k, std::to_string(v.as_integer())));
    out = static_cast<std::uint64_t>(v.as_integer());
  }
  void ReadValue(const KeyDoc&, const std::string& key, TomlValue v, std::vector<std::string>& out) const {
    if (!v.is(TomlKind::kArray)) Throw(key, v, "expected an array of strings");
    out.clear();
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v.item(i).is(TomlKind::kString)) Throw(key, v, "expected an array of strings");
      out.emplace_back(v.item(i).as_string());
    }
  }
  template <class E>
    requires std::is_enum_v<E>
  void ReadValue(const KeyDoc&, const std::string& key, TomlValue v, E& out) const {
    if (!v.is(TomlKind::kString)) Throw(key, v, "expected a string");
    const auto& table = keys::TableOf(out);
    if (const auto value = table.Parse(v.as_string())) {
      out = *value;
      return;
    }
    Throw(key, v, fmt::format("\"{}\" is unknown; one of {}", v.as_string(), table.Join(", ")));
  }
  // [controller.durations] and [controller.instructions]: a table of instruction mnemonics
  template <class Each>
  void ReadInstructionTable(const std::string& key, TomlValue v, Each&& each) {
    if (!v.is(TomlKind::kTable)) Throw(key, v, "expected a table");
    std::set<vm::Opcode> seen;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string full = fmt::format("{}.{}", key, v.key(i));
      positions_[full] = v.key_position(i);
      const auto op = vm::ParseMnemonic(v.key(i));
      if (!op) Throw(full, v.value(i), fmt::format("unknown instruction ({})", vm::MnemonicList()));
      if (!seen.insert(*op).second) Throw(full, v.value(i), fmt::format("{} is given twice", vm::Mnemonic(*op)));
      each(full, *op, v.value(i));
    }
  }
  void ReadValue(const KeyDoc& k, const std::string& key, TomlValue v, Durations& out) {
    ReadInstructionTable(key, v, [&](const std::string& full, vm::Opcode op, TomlValue d) {
      double& seconds = out[static_cast<std::size_t>(vm::Index(op))];
      ReadValue(k, full, d, seconds);
      // 0 stands for "not set" inside, so it is refused here rather than by the range check
      if (!k.range->Contains(seconds)) Throw(full, d, OutOfRange(k, fmt::format("{}", seconds)));
    });
  }
  void ReadValue(const KeyDoc& k, const std::string& key, TomlValue v, vm::Language& out) {
    out = vm::Language::Empty();
    ReadInstructionTable(key, v, [&](const std::string& full, vm::Opcode op, TomlValue w) {
      int weight = 0;
      ReadValue(k, full, w, weight);
      if (!k.range->Contains(weight)) Throw(full, w, OutOfRange(k, std::to_string(weight)));
      out.SetWeight(op, static_cast<std::uint32_t>(weight));
    });
  }

  const TomlDocument& doc_;
  const std::string& source_;
  std::map<std::string, TomlPosition> positions_;
};

// --- checks -------------------------------------------------------------------------------

// every number within its key's range
void CheckRanges(const Experiment& e) {
  keys::ForEachKey(e, [](const KeyDoc& k, const auto& field) {
    using T = std::decay_t<decltype(field)>;
    if (!k.range) return;
    if constexpr (std::is_same_v<T, std::uint64_t>) {
      if (field > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        Fail(k.full(), OutOfRange(k, std::to_string(field)));
      }
    } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (!k.range->Contains(static_cast<double>(field))) Fail(k.full(), OutOfRange(k, fmt::format("{}", field)));
    } else if constexpr (std::is_same_v<T, Durations>) {
      for (vm::Opcode op : vm::kAllOpcodes) {
        const double d = field[static_cast<std::size_t>(vm::Index(op))];
        if (d != 0.0 && !k.range->Contains(d)) {
          Fail(fmt::format("{}.{}", k.full(), vm::Mnemonic(op)), OutOfRange(k, fmt::format("{}", d)));
        }
      }
    } else if constexpr (std::is_same_v<T, vm::Language>) {
      for (vm::Opcode op : vm::kAllOpcodes) {
        if (!k.range->Contains(field.Weight(op))) {
          Fail(fmt::format("{}.{}", k.full(), vm::Mnemonic(op)), OutOfRange(k, std::to_string(field.Weight(op))));
        }
      }
    }
  });
}

// a name as an error shows it: control characters escaped, so the message prints what is there
std::string Shown(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 32 || u == 127) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;
    }
  }
  return out;
}

// the rules that tie keys together, and those no range states; errors carry the key only
void CheckFields(const Experiment& e) {
  CheckRanges(e);
  if (e.name.empty()) Fail("name", "must not be empty");
  // the default output folder is out/NAME: the name must stay one folder inside out/
  const bool control = std::any_of(e.name.begin(), e.name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 32 || u == 127;
  });
  if (e.name == "." || e.name == ".." || e.name.find_first_of("/\\") != std::string::npos || control ||
      e.name.size() > 200) {
    Fail("name",
         fmt::format("\"{}\" must be a plain folder name (no '/' or '\\', not '.' or '..', no control characters, at "
                     "most 200 characters): the output folder is out/NAME",
                     Shown(e.name.size() > 200 ? e.name.substr(0, 40) + "..." : e.name)));
  }
  if (e.robot.model.empty()) Fail("robot.model", "must name a built-in robot or a model file");
  const sim::SimulationDef& s = e.simulation;
  const double step = e.robot.timestep;
  if (s.duration < step) {
    Fail("simulation.duration",
         fmt::format("= {} s is shorter than one time step (simulation.timestep = {} s)", s.duration, step));
  }
  if (s.duration / step > kMaxStepsPerEpisode) {
    Fail("simulation.duration", fmt::format("= {} s at simulation.timestep = {} s is {:.4g} steps an evaluation; at "
                                            "most {:.0f}",
                                            s.duration, step, s.duration / step, kMaxStepsPerEpisode));
  }
  try {
    vm::Validate(e.controller);
  } catch (const InputError& error) {
    throw error.Within("controller", "");
  }
  const evo::EvolutionDef& v = e.evolution;
  const std::int64_t lines = static_cast<std::int64_t>(v.population) * v.max_length;
  if (lines > kMaxPopulationLines) {
    Fail("evolution.population",
         fmt::format("= {} with evolution.max_length = {} is {} program lines (up to {} MiB); at most {}", v.population,
                     v.max_length, lines, lines * 6 / (1 << 20), kMaxPopulationLines));
  }
  if (v.min_length > v.max_length) {
    Fail("evolution.min_length", fmt::format("= {} exceeds evolution.max_length = {}", v.min_length, v.max_length));
  }
  if (v.reproduction + v.mutation + v.crossover == 0) {
    Fail("evolution.reproduction", "reproduction, mutation and crossover weights are all 0");
  }
  if (v.crossover > 0 && v.population < 4) Fail("evolution.population", "crossover needs at least 4");
  if (evo::TournamentsPerGeneration(v) < 1) {
    Fail("evolution.tournaments_per_generation", "gives no tournament at this population size");
  }
  if (e.init.import_fraction > 0.0 && e.init.import.empty()) {
    Fail("init.import", "import_fraction is above 0 but nothing is imported");
  }
}

// a value as ExperimentParameters shows it: strings bare, arrays as TOML
std::string ValueText(TomlValue v) {
  switch (v.kind()) {
    case TomlKind::kString:
    case TomlKind::kDatetime:
      return std::string(v.as_string());
    case TomlKind::kInteger:
      return std::to_string(v.as_integer());
    case TomlKind::kFloat:
      return fmt::format("{}", v.as_float());  // the shortest form that reads back the same
    case TomlKind::kBoolean:
      return v.as_boolean() ? "true" : "false";
    case TomlKind::kArray: {
      std::string items;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const TomlValue item = v.item(i);
        if (i > 0) items += ", ";
        items += item.is(TomlKind::kString) ? TomlString(item.as_string()) : ValueText(item);
      }
      return "[" + items + "]";
    }
    case TomlKind::kTable:
      break;
  }
  return "";
}

}  // namespace

Experiment ParseExperiment(const std::string& text, const std::string& source) {
  TomlDocument doc;
  try {
    doc = TomlDocument::Parse(text, source);
  } catch (const ParseError& e) {
    throw ParseError(source, e.line(), e.column(), "TOML syntax error: " + e.message());
  }
  Reader reader(doc, source);
  reader.RejectUnknown();
  Experiment e;
  keys::ForEachKey(e, [&reader](const KeyDoc& k, auto& field) { reader.Read(k, field); });
  try {
    CheckFields(e);
  } catch (const InputError& error) {
    const TomlPosition p = reader.PositionOf(error.key());
    throw error.Within("", source, p.line, p.column);
  }
  return e;
}

int KeyLine(const std::string& text, const std::string& key) {
  std::optional<TomlDocument> doc;
  try {
    doc = TomlDocument::Parse(text, "");
  } catch (const InputError&) {
    return 0;
  }
  // "a.b.c": the table path, then the key
  TomlValue v = doc->root();
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const auto index = v.is(TomlKind::kTable) ? v.find_index(part) : std::nullopt;
    if (!index) return 0;
    if (dot == std::string::npos) return v.key_position(*index).line;
    v = v.value(*index);
    start = dot + 1;
  }
}

void Validate(const Experiment& e, const std::string& source) {
  try {
    CheckFields(e);
  } catch (const InputError& error) {
    throw error.Within("", source);
  }
}

std::string FormatExperiment(const Experiment& e) {
  std::string out;
  std::string_view section;
  keys::ForEachKey(e, [&](const KeyDoc& k, const auto& field) {
    using T = std::decay_t<decltype(field)>;
    if (k.section != section) {
      section = k.section;
      out += fmt::format("\n[{}]\n", section);
    }
    if constexpr (std::is_same_v<T, Durations>) {
      out += fmt::format("\n[{}]\n", k.full());
      for (vm::Opcode op : vm::kAllOpcodes) {
        const double d = field[static_cast<std::size_t>(vm::Index(op))];
        if (d != 0.0) out += fmt::format("{} = {}\n", vm::Mnemonic(op), d);
      }
    } else if constexpr (std::is_same_v<T, vm::Language>) {
      out += fmt::format("\n[{}]\n", k.full());
      for (vm::Opcode op : vm::kAllOpcodes) {
        if (field.Allows(op)) out += fmt::format("{} = {}\n", vm::Mnemonic(op), field.Weight(op));
      }
    } else if constexpr (std::is_same_v<T, std::string>) {
      out += fmt::format("{} = {}\n", k.key, TomlString(field));
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      std::string items;
      for (const std::string& s : field) {
        if (!items.empty()) items += ", ";
        items += TomlString(s);
      }
      out += fmt::format("{} = [{}]\n", k.key, items);
    } else if constexpr (std::is_enum_v<T>) {
      out += fmt::format("{} = {}\n", k.key, TomlString(keys::TableOf(field).Name(field)));
    } else {
      out += fmt::format("{} = {}\n", k.key, field);  // numbers in their shortest exact form
    }
  });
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
  if (!sim::IsBuiltinRobotName(e.robot.model)) relative(e.robot.model);
  relative(e.init.import);
  return e;
}

std::vector<std::pair<std::string, std::string>> ExperimentParameters(const Experiment& e) {
  const TomlDocument doc = TomlDocument::Parse(FormatExperiment(e), "<resolved experiment>");
  std::vector<std::pair<std::string, std::string>> out;
  // top-level keys first, then each table's, recursively; keys sorted within a table
  const auto walk = [&out](const auto& self, TomlValue table, const std::string& prefix) -> void {
    std::vector<std::size_t> order(table.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&table](std::size_t a, std::size_t b) { return table.key(a) < table.key(b); });
    std::stable_partition(order.begin(), order.end(),
                          [&table](std::size_t i) { return !table.value(i).is(TomlKind::kTable); });
    for (const std::size_t i : order) {
      const TomlValue v = table.value(i);
      const std::string key = prefix + std::string(table.key(i));
      if (v.is(TomlKind::kTable)) {
        self(self, v, key + ".");
      } else {
        out.emplace_back(key, ValueText(v));
      }
    }
  };
  walk(walk, doc.root(), "");
  return out;
}

int ImportCount(const Experiment& e) {
  return static_cast<int>(std::lround(e.init.import_fraction * e.evolution.population));
}

double ImportFractionFor(std::size_t programs, int population) {
  return std::min(1.0, static_cast<double>(programs) / static_cast<double>(population));
}

}  // namespace sigel::config
