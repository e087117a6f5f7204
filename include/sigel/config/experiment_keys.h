// The keys of an experiment file as one table (docs/experiments.md): name, type, unit, what it
// means and its choices. The dashboard's form is built from it; a test holds it equal to the keys
// the parser reads and FormatExperiment writes, so the three cannot drift apart. Defaults are not
// in the table: they come from a default Experiment (ExperimentDefaults), the parser's own.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sigel::config {

enum class KeyType { kString, kInteger, kNumber, kBoolean, kStringList, kWeights, kDurations };
// "string", "integer", "number", "boolean", "string_list", "weights", "durations"
std::string_view KeyTypeName(KeyType t);

struct KeyDoc {
  std::string_view section;  // "" for top-level keys, else "robot", "controller", ...
  std::string_view key;
  KeyType type = KeyType::kString;
  std::string_view unit;  // "" when it has none
  std::string_view doc;
  std::string_view choices;  // space-separated valid values, "" when free
};

// every key, in file order: top-level keys first, then each table's
std::span<const KeyDoc> ExperimentKeys();

// ("section.key", default value as ExperimentParameters writes it) of a default Experiment; the
// [controller.instructions] weights appear as "controller.instructions.OP" (durations likewise,
// where set)
std::vector<std::pair<std::string, std::string>> ExperimentDefaults();

}  // namespace sigel::config
