#include "sigel/config/experiment_keys.h"

#include <cassert>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sigel/config/experiment.h"
#include "src/config/experiment_key_table.h"

namespace sigel::config {

bool KeyRange::Contains(double v) const {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string KeyDoc::full() const {
  return section.empty() ? std::string(key) : fmt::format("{}.{}", section, key);
}

std::string KeyDoc::RangeText() const {
  if (!range) return "";
  const KeyRange& r = *range;
  const bool integer = type == KeyType::kInteger || type == KeyType::kWeights;
  const auto number = [integer](double v) {
    if (std::isinf(v)) return std::string("inf");
    return integer ? fmt::format("{}", static_cast<long long>(v)) : fmt::format("{}", v);
  };
  // the seed's top is 2^63 - 1, which a double cannot hold
  const std::string hi = full() == "seed" ? "9223372036854775807" : number(r.hi);
  std::string text = integer ? fmt::format("{}..{}", number(r.lo), hi)
                             : fmt::format("{}{}, {}{}", r.lo_open ? "(" : "[", number(r.lo), hi, r.hi_open ? ")" : "]");
  if (!unit.empty()) text += fmt::format(" {}", unit);
  return text;
}

std::string KeyDoc::Help() const {
  std::string text(doc);
  if (range) text += fmt::format(", {}", RangeText());
  if (!choices.empty() && type != KeyType::kWeights && type != KeyType::kDurations) {
    text += fmt::format(" ({})", choices);
  }
  if (!note.empty()) text += fmt::format("; {}", note);
  return text;
}

std::span<const KeyDoc> ExperimentKeys() {
  static const std::vector<KeyDoc> table = [] {
    using namespace keys;
    const Experiment e;
    std::vector<KeyDoc> rows;
#define SIGEL_KEY_DOC(section, key, field, unit, range, note, doc) \
  rows.push_back(KeyDoc{section, #key, TypeOf(field), unit, doc, ChoicesOf(field), range, note});
    SIGEL_EXPERIMENT_KEYS(SIGEL_KEY_DOC, e)
#undef SIGEL_KEY_DOC
    return rows;
  }();
  return table;
}

const KeyDoc& FindKey(std::string_view full) {
  for (const KeyDoc& k : ExperimentKeys()) {
    if (k.full() == full) return k;
  }
  assert(false && "a key of the table");
  return ExperimentKeys().front();
}

std::vector<std::pair<std::string, std::string>> ExperimentDefaults() { return ExperimentParameters(Experiment{}); }

std::string KeysMarkdown() {
  std::map<std::string, std::string> defaults;
  for (const auto& [k, v] : ExperimentDefaults()) defaults[k] = v;
  std::string out = "| key | type | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const KeyDoc& k : ExperimentKeys()) {
    const std::string full = k.full();
    std::string value;
    if (k.type == KeyType::kWeights || k.type == KeyType::kDurations) {
      for (const auto& [name, v] : defaults) {
        if (name.rfind(full + ".", 0) == 0) value += fmt::format("{}{}={}", value.empty() ? "" : " ", name.substr(full.size() + 1), v);
      }
    } else if (auto it = defaults.find(full); it != defaults.end()) {
      value = k.type == KeyType::kString ? fmt::format("\"{}\"", it->second) : it->second;
    }
    std::string meaning(k.doc);
    if (!k.note.empty()) meaning += fmt::format("; {}", k.note);
    const bool table = k.type == KeyType::kWeights || k.type == KeyType::kDurations;
    if (!k.choices.empty()) meaning += fmt::format(" ({}: {})", table ? "keys" : "one of", k.choices);
    std::string range = k.RangeText();
    out += fmt::format("| `{}` | {} | {} | {} | {} |\n", full, KeyTypeName(k.type), value.empty() ? "" : "`" + value + "`",
                       range, meaning);
  }
  return out;
}

}  // namespace sigel::config
