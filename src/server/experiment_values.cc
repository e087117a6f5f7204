#include "sigel/server/experiment_values.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "sigel/config/experiment_keys.h"
#include "sigel/config/toml_document.h"
#include "sigel/server/api_error.h"

namespace sigel::server {

namespace {

using nlohmann::json;
using config::KeyDoc;
using config::KeyType;

[[noreturn]] void Fail(const std::string& field, const std::string& message) {
  throw ApiError(400, fmt::format("{}: {}", field, message), field);
}

// a client's text in a message: long ones cut, so that an error stays one line
std::string Shown(std::string_view text) {
  constexpr std::size_t kMax = 40;
  if (text.size() <= kMax) return std::string(text);
  return fmt::format("{}... ({} characters)", text.substr(0, kMax), text.size());
}

bool IsDecimalInteger(std::string_view s) {
  if (!s.empty() && s.front() == '-') s.remove_prefix(1);
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// an integer as TOML writes it (64-bit signed, no leading zeros); beyond 64 bits it is out of the
// key's range, said as the parser says it
std::string IntegerText(const KeyDoc& k, const std::string& field, const json& v) {
  std::string digits;
  if (v.is_number_unsigned()) {
    digits = std::to_string(v.get<std::uint64_t>());
  } else if (v.is_number_integer()) {
    digits = std::to_string(v.get<std::int64_t>());
  } else if (v.is_string() && IsDecimalInteger(v.get_ref<const std::string&>())) {
    digits = v.get<std::string>();
  } else {
    Fail(field, "expected an integer (a JSON integer or a string of decimal digits)");
  }
  std::int64_t n = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    const std::string range = k.RangeText();
    Fail(field, fmt::format("= {}: must be {}", Shown(digits), range.empty() ? "a 64-bit integer" : "in " + range));
  }
  return std::to_string(n);
}

// a number in its shortest exact form, as FormatExperiment writes one
std::string NumberText(const std::string& field, const json& v) {
  double d = 0.0;
  bool ok = false;
  if (v.is_number()) {
    d = v.get<double>();
    ok = true;
  } else if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
    ok = ec == std::errc() && end == s.data() + s.size();
  }
  if (!ok || !std::isfinite(d)) Fail(field, "expected a number (a JSON number or a string holding one)");
  return fmt::format("{}", d);
}

std::string StringListText(const std::string& field, const json& v) {
  if (!v.is_array()) Fail(field, "expected an array of strings");
  std::string items;
  for (const json& item : v) {
    if (!item.is_string()) Fail(field, "expected an array of strings");
    if (!items.empty()) items += ", ";
    items += config::TomlString(item.get_ref<const std::string&>());
  }
  return fmt::format("[{}]", items);
}

std::string ValueText(const KeyDoc& k, const std::string& field, const json& v) {
  switch (k.type) {
    case KeyType::kInteger:
      return IntegerText(k, field, v);
    case KeyType::kNumber:
      return NumberText(field, v);
    case KeyType::kBoolean:
      if (!v.is_boolean()) Fail(field, "expected true or false");
      return v.get<bool>() ? "true" : "false";
    case KeyType::kStringList:
      return StringListText(field, v);
    case KeyType::kString:
      if (!v.is_string()) Fail(field, "expected a string");
      return config::TomlString(v.get_ref<const std::string&>());
    case KeyType::kWeights:
    case KeyType::kDurations:
      break;
  }
  Fail(field, "expected a single value");
}

// a table of mnemonics ([controller.instructions], [controller.durations]): the parser says
// which names are not instructions; names that are no bare TOML key are quoted to read back
std::string TableText(const KeyDoc& k, const std::string& field, const json& v) {
  if (!v.is_object()) Fail(field, "expected an object of instruction -> value");
  std::string out = fmt::format("[{}]\n", field);
  for (const auto& [name, value] : v.items()) {
    const bool bare = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
    const std::string entry = fmt::format("{}.{}", field, name);
    out += fmt::format("{} = {}\n", bare ? name : config::TomlString(name),
                       k.type == KeyType::kWeights ? IntegerText(k, entry, value) : NumberText(entry, value));
  }
  return out;
}

}  // namespace

std::string ExperimentText(const json& values) {
  if (!values.is_object()) throw ApiError(400, "\"values\" must be an object of \"section.key\": value", "values");
  const std::span<const KeyDoc> keys = config::ExperimentKeys();
  for (auto it = values.begin(); it != values.end(); ++it) {
    const std::string& key = it.key();
    if (std::none_of(keys.begin(), keys.end(), [&key](const KeyDoc& k) { return k.full() == key; })) {
      Fail(key, "unknown key");
    }
  }
  std::string out;
  std::string_view section;
  bool opened = false;
  // a table's own tables ([controller.durations]) follow its other keys, which TOML needs
  std::string tables;
  for (const KeyDoc& k : keys) {
    const std::string full = k.full();
    const auto it = values.find(full);
    if (it == values.end()) continue;
    if (k.section != section) {
      out += tables;
      tables.clear();
      section = k.section;
      opened = false;
    }
    if (k.type == KeyType::kWeights || k.type == KeyType::kDurations) {
      tables += fmt::format("\n{}", TableText(k, full, *it));
      continue;
    }
    if (!section.empty() && !opened) {
      out += fmt::format("{}[{}]\n", out.empty() ? "" : "\n", section);
      opened = true;
    }
    out += fmt::format("{} = {}\n", k.key, ValueText(k, full, *it));
  }
  out += tables;
  // a text that starts with a table of its own has no top-level line before it
  if (!out.empty() && out.front() == '\n') out.erase(0, 1);
  return out;
}

}  // namespace sigel::server
