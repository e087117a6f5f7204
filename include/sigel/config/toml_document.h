// sigel's TOML 1.0 reader for experiment files. Written here rather than taken from a library
// because an experiment file may come from anyone (the dashboard accepts one over HTTP): the
// reader's cost is linear in its input, its recursion is bounded by the real nesting depth
// (arrays, inline tables and key paths together), and every key and value keeps its line and
// column, so an error names where it is. The tree is an arena of nodes: no recursion when it is
// destroyed, and values are light views into it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "sigel/common/enum_table.h"

namespace sigel::config {

// --- limits -------------------------------------------------------------------

// the deepest a value may sit below the root: each table, array or inline table is one level
inline constexpr int kMaxTomlNesting = 64;

// --- values -----------------------------------------------------------------------

// X(enumerator, name as error messages give it), in value order
#define SIGEL_TOML_KINDS(X)   \
  X(kString, "a string")      \
  X(kInteger, "an integer")   \
  X(kFloat, "a float")        \
  X(kBoolean, "a boolean")    \
  X(kDatetime, "a date-time") \
  X(kArray, "an array")       \
  X(kTable, "a table")

enum class TomlKind : std::uint8_t { SIGEL_TOML_KINDS(SIGEL_ENUMERATOR) };
inline constexpr auto kTomlKinds = SIGEL_ENUM_TABLE(TomlKind, SIGEL_TOML_KINDS);

constexpr std::string_view TomlKindName(TomlKind kind) { return kTomlKinds.Name(kind); }

// 1-based line and column (in bytes) of a key or value; 0 where there is none (the root)
struct TomlPosition {
  int line = 0;
  int column = 0;
};

class TomlDocument;

// a value of a document; valid while the document lives
class TomlValue {
 public:
  TomlKind kind() const;
  TomlPosition position() const;
  bool is(TomlKind k) const { return kind() == k; }

  std::string_view as_string() const;  // a string, or a date-time's text
  std::int64_t as_integer() const;
  double as_float() const;
  bool as_boolean() const;

  // arrays: items; tables: entries in file order
  std::size_t size() const;
  TomlValue item(std::size_t i) const;
  std::string_view key(std::size_t i) const;
  TomlPosition key_position(std::size_t i) const;
  TomlValue value(std::size_t i) const;
  // the entry `key` of a table, or its index
  std::optional<TomlValue> find(std::string_view key) const;
  std::optional<std::size_t> find_index(std::string_view key) const;

 private:
  friend class TomlDocument;
  TomlValue(const TomlDocument* doc, std::int32_t node) : doc_(doc), node_(node) {}
  const TomlDocument* doc_;
  std::int32_t node_;
};

// --- documents ------------------------------------------------------------------

class TomlDocument {
 public:
  // throws ParseError "SOURCE:LINE:COLUMN: message" for text that is not TOML 1.0 (not UTF-8,
  // a syntax error, a key defined twice, nesting deeper than kMaxTomlNesting)
  static TomlDocument Parse(std::string_view text, const std::string& source);

  TomlValue root() const { return {this, 0}; }

 private:
  friend class TomlValue;
  friend class TomlParser;
  struct Node {
    TomlKind kind = TomlKind::kTable;
    std::uint8_t flags = 0;  // how a table was made (TomlParser)
    std::int16_t depth = 0;
    TomlPosition position;
    std::string text;  // a string's value, a date-time's text
    std::int64_t integer = 0;
    double number = 0.0;
    std::vector<std::int32_t> children;  // array items, table values
    std::vector<std::string> keys;       // table keys, beside children
    std::vector<TomlPosition> key_positions;
    std::unordered_map<std::string, std::int32_t> index;  // key -> position in children
  };
  std::vector<Node> nodes_;
};

// --- writing ----------------------------------------------------------------------

// `text` as a TOML basic string, quoted and escaped, that reads back as `text`
std::string TomlString(std::string_view text);

}  // namespace sigel::config
