// The keys of an experiment file as one table (src/config/experiment_key_table.h): name, type,
// unit, range, what it means and its choices, beside the field it fills. The parser, the
// formatter, the range checks, the dashboard's form, the command line's overrides and the table
// in docs/experiments.md are all made from it. Defaults are not in the table: they come from a
// default Experiment (ExperimentDefaults), the parser's own.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sigel/common/enum_table.h"

namespace sigel::config {

// --- types and ranges -----------------------------------------------------------

// X(enumerator, name as the key list of the API and docs/experiments.md give it), in value order
#define SIGEL_KEY_TYPES(X)      \
  X(kString, "string")          \
  X(kInteger, "integer")        \
  X(kNumber, "number")          \
  X(kBoolean, "boolean")        \
  X(kStringList, "string_list") \
  X(kWeights, "weights")        \
  X(kDurations, "durations")

enum class KeyType { SIGEL_KEY_TYPES(SIGEL_ENUMERATOR) };
inline constexpr auto kKeyTypes = SIGEL_ENUM_TABLE(KeyType, SIGEL_KEY_TYPES);

constexpr std::string_view KeyTypeName(KeyType t) { return kKeyTypes.Name(t); }

// the values a number may take: lo..hi for integers, [lo, hi] with either end open for numbers
struct KeyRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
  bool Contains(double v) const;
};

// --- the table --------------------------------------------------------------------

struct KeyDoc {
  std::string_view section;  // "" for top-level keys, else "robot", "controller", ...
  std::string_view key;
  KeyType type = KeyType::kString;
  std::string_view unit;  // "" when it has none
  std::string_view doc;
  std::string choices;  // space-separated valid values, "" when free
  std::optional<KeyRange> range;
  std::string_view note;  // what a special value means, e.g. "0 = off"; "" when none

  std::string full() const;  // "section.key"
  // "2..1000000", "(0, 100000] s", "" without a range
  std::string RangeText() const;
  // doc, then the range and note: the command line's help
  std::string Help() const;
};

// every key, in file order: top-level keys first, then each table's
std::span<const KeyDoc> ExperimentKeys();
// the key "section.key" (a key of the table: asserted)
const KeyDoc& FindKey(std::string_view full);

// ("section.key", default value as ExperimentParameters writes it) of a default Experiment; the
// [controller.instructions] weights appear as "controller.instructions.OP" (durations likewise,
// where set)
std::vector<std::pair<std::string, std::string>> ExperimentDefaults();

// the table as Markdown, one row a key (key, type, default, range, unit, meaning): the table of
// docs/experiments.md
std::string KeysMarkdown();

}  // namespace sigel::config
