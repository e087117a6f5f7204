// Enumerations made from X-tables, as vm/opcode.h makes the opcodes: one macro list of rows
// X(enumerator, "name") in value order declares the enumerators, and SIGEL_ENUM_TABLE makes
// from the same list the names and the list of all values, so that printing, parsing and
// listing cannot disagree with the enumeration:
//
//   #define SIGEL_COLOURS(X) X(kRed, "red") X(kGreen, "green")
//   enum class Colour { SIGEL_COLOURS(SIGEL_ENUMERATOR) };
//   inline constexpr auto kColours = SIGEL_ENUM_TABLE(Colour, SIGEL_COLOURS);
//   kColours.Name(Colour::kRed) == "red", kColours.Parse("green"), kColours.values
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace sigel {

template <class E, std::size_t N>
struct EnumTable {
  std::array<E, N> values;  // every value, in the table's order (which is the enumerators')
  std::array<std::string_view, N> names;

  // "?" for a value outside the table (one cast from a number)
  constexpr std::string_view Name(E e) const {
    const auto i = static_cast<std::size_t>(e);
    return i < N ? names[i] : "?";
  }
  // nullopt if `name` names no value (exact, case-sensitive)
  constexpr std::optional<E> Parse(std::string_view name) const {
    for (std::size_t i = 0; i < N; ++i) {
      if (names[i] == name) return values[i];
    }
    return std::nullopt;
  }
  // every name between `separator`s, the last two between `last` ("a, b or c")
  std::string Join(std::string_view separator, std::string_view last) const {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) {
      if (i > 0) out += i + 1 == N ? last : separator;
      out += names[i];
    }
    return out;
  }
  std::string Join(std::string_view separator) const { return Join(separator, separator); }
};

// consteval: a table whose values are not 0, 1, ... in order (Name indexes by value) does not compile
template <class E, std::size_t N>
consteval EnumTable<E, N> MakeEnumTable(std::array<E, N> values, std::array<std::string_view, N> names) {
  for (std::size_t i = 0; i < N; ++i) {
    if (static_cast<std::size_t>(values[i]) != i) throw "enumerators out of table order";
  }
  return {values, names};
}

}  // namespace sigel

// a row as its enumerator: `enum class E { TABLE(SIGEL_ENUMERATOR) };`
#define SIGEL_ENUMERATOR(enumerator, name) enumerator,
#define SIGEL_ENUM_NAME_(enumerator, name) std::string_view{name},
// the EnumTable of enumeration E made by TABLE (`using enum` lets each row name its enumerator bare)
#define SIGEL_ENUM_TABLE(E, TABLE)                                                 \
  ::sigel::MakeEnumTable(                                                          \
      [] {                                                                         \
        using enum E;                                                              \
        return std::array{TABLE(SIGEL_ENUMERATOR)};                                \
      }(),                                                                         \
      std::array{TABLE(SIGEL_ENUM_NAME_)})
