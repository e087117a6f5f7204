// sigel's TOML reader: TOML 1.0's values and rules, positions on every key and value, and inputs
// that cannot drive it deep or slow (each 1 MB shape ends in one pass, or with a clear error).
#include "sigel/config/toml_document.h"

// GCC 12 warns falsely on string concatenation at -O3 (GCC bug 105329)
#pragma GCC diagnostic ignored "-Wrestrict"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"

namespace sigel::config {
namespace {

TomlDocument Parse(const std::string& text) { return TomlDocument::Parse(text, "t.toml"); }

// "LINE:COLUMN: message" of the error the text gives, "" if it parses
std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    return std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": " + e.message();
  }
  return "";
}

TEST(TomlDocument, ReadsEveryKindOfValue) {
  const TomlDocument doc = Parse(
      "s = \"a\\tb \\u00e9\"\nl = 'C:\\path'\ni = -1_000\nh = 0xff\no = 0o17\nb = 0b101\nf = 6.5e-1\n"
      "inf = -inf\nt = true\nd = 1979-05-27T07:32:00Z\nlt = 07:32:00\narr = [1, \"x\", [2]]\n"
      "tab = { a = 1, b.c = 2 }\n");
  const TomlValue r = doc.root();
  EXPECT_EQ(r.find("s")->as_string(), "a\tb \xc3\xa9");
  EXPECT_EQ(r.find("l")->as_string(), "C:\\path");
  EXPECT_EQ(r.find("i")->as_integer(), -1000);
  EXPECT_EQ(r.find("h")->as_integer(), 255);
  EXPECT_EQ(r.find("o")->as_integer(), 15);
  EXPECT_EQ(r.find("b")->as_integer(), 5);
  EXPECT_DOUBLE_EQ(r.find("f")->as_float(), 0.65);
  EXPECT_TRUE(std::isinf(r.find("inf")->as_float()));
  EXPECT_TRUE(r.find("t")->as_boolean());
  EXPECT_EQ(r.find("d")->kind(), TomlKind::kDatetime);
  EXPECT_EQ(r.find("lt")->kind(), TomlKind::kDatetime);
  const TomlValue arr = *r.find("arr");
  ASSERT_EQ(arr.size(), 3u);
  EXPECT_EQ(arr.item(2).item(0).as_integer(), 2);
  EXPECT_EQ(r.find("tab")->find("b")->find("c")->as_integer(), 2);
}

TEST(TomlDocument, MultiLineStringsFollowTheSpec) {
  const TomlDocument doc =
      Parse("a = \"\"\"\nline \\\n    joined\"\"\"\nb = \"\"\"two quotes: \"\"\"\"\"\nc = '''\nraw \\n'''\n");
  EXPECT_EQ(doc.root().find("a")->as_string(), "line joined");
  EXPECT_EQ(doc.root().find("b")->as_string(), "two quotes: \"\"");
  EXPECT_EQ(doc.root().find("c")->as_string(), "raw \\n");
}

TEST(TomlDocument, TablesKeepFileOrderAndPositions) {
  const TomlDocument doc = Parse("z = 1\n[robot]\n  model = \"x\"\n[[runs]]\nn = 1\n[[runs]]\nn = 2\n");
  const TomlValue r = doc.root();
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.key(0), "z");
  EXPECT_EQ(r.key(1), "robot");
  const TomlValue robot = *r.find("robot");
  EXPECT_EQ(robot.key_position(0).line, 3);
  EXPECT_EQ(robot.key_position(0).column, 3);
  EXPECT_EQ(robot.value(0).position().column, 11);
  EXPECT_EQ(r.find("runs")->size(), 2u);
  EXPECT_EQ(r.find("runs")->item(1).find("n")->as_integer(), 2);
}

TEST(TomlDocument, RefusesWhatTomlForbidsAtItsPosition) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a = 1\na = 2\n", "2:1: a is defined twice"},
      {"[a]\n[a]\n", "2:1: [a]: the table is defined twice"},
      {"a.b = 1\n[a]\n", "2:1: [a]: the table is defined twice"},
      {"a = {b = 1}\na.c = 2\n", "2:1: a is already defined as a table"},
      {"a = [1]\n[[a]]\n", "2:1: [[a]]: a is already defined and is not an array of tables"},
      {"x = \"\"\"a\"\"\"\"\"\"\n", "1:9: too many quotes at the end of a multi-line string"},
      {"x = nope\n", "1:5: expected a value, found 'nope' (strings are quoted)"},
      {"x = 1 2\n", "1:7: expected the end of the line, found '2'"},
      {"x = 01\n", "1:5: '01': an integer has no leading zeros"},
      {"x = 9223372036854775808\n", "1:5: '9223372036854775808' is out of the range of a 64-bit integer"},
      {"x = 1e999\n", "1:5: '1e999' is out of the range of a double"},
      {"x = 'a\n'\n", "1:5: a string is not closed on its line"},
      {"x = \"\xff\"\n", "1:6: the text is not valid UTF-8"},
      {"x = {a=1,}\n", "1:10: a trailing ',' in an inline table"},
      {"x = 1\r", "1:6: a carriage return not followed by a newline"},
      {"x = \"\\q\"\n", "1:6: unknown escape '\\q'"},
      {"# a \x01 comment\n", "1:5: a control character in a comment"},
      {"x = [1,\n", "2:1: an array is not closed with ']'"},
      {"x = 0x_1\n", "1:5: '0x_1' is not a number"},
      {"x = 1__0\n", "1:5: '1__0' is not a number"},
      {"x = .5\n", "1:5: expected a value, found '.' (strings are quoted)"},
  };
  for (const auto& [text, error] : cases) EXPECT_EQ(ErrorOf(text), error) << text;
}

// the shapes an attacker would send, 1 MB each: every one ends in one pass over the text, with
// its value or with an error at the place nesting goes too deep
TEST(TomlDocument, AnyShapeOfAMegabyteEndsAtOnce) {
  constexpr std::size_t n = 1 << 20;
  std::string dotted;
  for (std::size_t i = 0; i < n / 2; ++i) dotted += i == 0 ? "a" : ".a";
  std::string many_keys;
  for (std::size_t i = 0; many_keys.size() < n; ++i) many_keys += "k" + std::to_string(i) + " = 1\n";
  std::string array = "x = [";
  while (array.size() < n) array += "1,";
  array += "]";
  struct Shape {
    std::string name;
    std::string text;
    std::string error;  // "" = it parses
  };
  const std::vector<Shape> shapes = {
      {"nested arrays", "x = " + std::string(n, '['), "1:69: arrays, tables and keys nested deeper than 64 levels"},
      {"inline tables", [&] {
         std::string s = "x = ";
         while (s.size() < n) s += "{a=";
         return s;
       }(),
       "1:197: arrays, tables and keys nested deeper than 64 levels"},
      {"dotted key", dotted + " = 1", "1:129: a key of more than 64 parts"},
      {"dotted header", "[" + dotted + "]", "1:130: a key of more than 64 parts"},
      {"brackets hidden after a multi-line string", "name = \"\"\"a\"\"\"\"\nx = " + std::string(10000, '['),
       "2:69: arrays, tables and keys nested deeper than 64 levels"},
      {"long comment", "#" + std::string(n, 'c') + "\nx = 1\n", ""},
      {"basic string", "x = \"" + std::string(n, 'b') + "\"", ""},
      {"escaped string", [&] {
         std::string s = "x = \"";
         while (s.size() < n) s += "\\n\\u00e9";
         return s + "\"";
       }(),
       ""},
      {"literal string", "x = '" + std::string(n, 'b') + "'", ""},
      {"multi-line basic string", "x = \"\"\"" + std::string(n, '\n') + "\"\"\"", ""},
      {"multi-line quotes", [&] {
         std::string s = "x = \"\"\"";
         while (s.size() < n) s += "\"\"a";
         return s + "\"\"\"";
       }(),
       ""},
      {"multi-line literal string", "x = '''" + std::string(n, 'l') + "'''", ""},
      {"line-ending backslash", "x = \"\"\"\\" + std::string(n, '\n') + "a\"\"\"", ""},
      {"unclosed string", "x = \"\"\"" + std::string(n, 'a'), "1:5: a multi-line string is not closed with \"\"\""},
      {"many keys", many_keys, ""},
      {"long array", array, ""},
  };
  for (const Shape& s : shapes) EXPECT_EQ(ErrorOf(s.text), s.error) << s.name;
}

TEST(TomlDocument, WrittenStringsReadBack) {
  for (const std::string& s : {std::string("plain"), std::string("q\"uo\\te"), std::string("tab\tnl\ncr\r"),
                              std::string("\x01\x7f control"), std::string("\xc3\xa9t\xc3\xa9")}) {
    const TomlDocument doc = Parse("x = " + TomlString(s) + "\n");
    EXPECT_EQ(doc.root().find("x")->as_string(), s);
  }
}

}  // namespace
}  // namespace sigel::config
