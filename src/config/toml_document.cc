#include "sigel/config/toml_document.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel::config {

// --- values ---------------------------------------------------------------------

TomlKind TomlValue::kind() const { return doc_->nodes_[static_cast<std::size_t>(node_)].kind; }
TomlPosition TomlValue::position() const { return doc_->nodes_[static_cast<std::size_t>(node_)].position; }

std::string_view TomlValue::as_string() const {
  assert(is(TomlKind::kString) || is(TomlKind::kDatetime));
  return doc_->nodes_[static_cast<std::size_t>(node_)].text;
}
std::int64_t TomlValue::as_integer() const {
  assert(is(TomlKind::kInteger));
  return doc_->nodes_[static_cast<std::size_t>(node_)].integer;
}
double TomlValue::as_float() const {
  assert(is(TomlKind::kFloat));
  return doc_->nodes_[static_cast<std::size_t>(node_)].number;
}
bool TomlValue::as_boolean() const {
  assert(is(TomlKind::kBoolean));
  return doc_->nodes_[static_cast<std::size_t>(node_)].integer != 0;
}

std::size_t TomlValue::size() const { return doc_->nodes_[static_cast<std::size_t>(node_)].children.size(); }
TomlValue TomlValue::item(std::size_t i) const {
  return {doc_, doc_->nodes_[static_cast<std::size_t>(node_)].children.at(i)};
}
std::string_view TomlValue::key(std::size_t i) const { return doc_->nodes_[static_cast<std::size_t>(node_)].keys.at(i); }
TomlPosition TomlValue::key_position(std::size_t i) const {
  return doc_->nodes_[static_cast<std::size_t>(node_)].key_positions.at(i);
}
TomlValue TomlValue::value(std::size_t i) const { return item(i); }

std::optional<std::size_t> TomlValue::find_index(std::string_view key) const {
  const auto& index = doc_->nodes_[static_cast<std::size_t>(node_)].index;
  const auto it = index.find(std::string(key));
  if (it == index.end()) return std::nullopt;
  return static_cast<std::size_t>(it->second);
}
std::optional<TomlValue> TomlValue::find(std::string_view key) const {
  const auto i = find_index(key);
  if (!i) return std::nullopt;
  return value(*i);
}

// --- the parser -------------------------------------------------------------------

namespace {

// how a table came to be: TOML 1.0 forbids defining one twice, by a header after dotted keys
// made it, or adding to an inline table or a static array
enum TableFlag : std::uint8_t {
  kImplicit = 0,        // made as the parent of a header or a dotted key
  kByHeader = 1,        // [table] defined it
  kByDottedKey = 2,     // a.b = 1 made it
  kFrozen = 4,          // an inline table (or inside one): complete as written
  kArrayOfTables = 8,   // an array made by [[array]]
};

bool IsBareKeyChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
// control characters TOML allows nowhere but in multi-line strings (tab is always allowed)
bool IsControl(unsigned char c) { return (c < 0x20 && c != '\t') || c == 0x7f; }

// the length of the UTF-8 sequence at `s`, 0 if it is not a valid one (overlong forms,
// surrogates and code points above U+10FFFF are not)
std::size_t Utf8Length(std::string_view s) {
  const auto b = [&s](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char c = b(0);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
    cp = c & 0x1fu;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    cp = c & 0x0fu;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    cp = c & 0x07u;
  } else {
    return 0;
  }
  if (s.size() < n) return 0;
  for (std::size_t i = 1; i < n; ++i) {
    if ((b(i) & 0xc0u) != 0x80u) return 0;
    cp = (cp << 6) | (b(i) & 0x3fu);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return 0;
  return n;
}

void AppendUtf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xc0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xe0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else {
    out += static_cast<char>(0xf0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  }
}

}  // namespace

// One pass over the text, recursive descent for values only (bounded by kMaxTomlNesting);
// tables are reached by index into the arena, so adding nodes never invalidates them.
class TomlParser {
 public:
  TomlParser(std::string_view text, const std::string& source, TomlDocument& doc)
      : text_(text), source_(source), doc_(doc) {}

  void Run() {
    CheckEncoding();
    doc_.nodes_.emplace_back();  // the root table
    doc_.nodes_[0].flags = kByHeader;
    std::int32_t current = 0;
    while (true) {
      SkipSpace();
      if (AtEnd()) break;
      const char c = Peek();
      if (c == '#' || c == '\n' || c == '\r') {
        EndOfLine();
      } else if (c == '[') {
        current = Header();
        EndOfLine();
      } else {
        KeyValue(current);
        EndOfLine();
      }
    }
  }

 private:
  using Node = TomlDocument::Node;
  struct KeyPart {
    std::string name;
    std::size_t offset;
  };

  // --- positions and errors
  [[noreturn]] void Fail(std::size_t offset, const std::string& message) const {
    const TomlPosition p = PositionOf(offset);
    throw ParseError(source_, p.line, p.column, message);
  }
  TomlPosition PositionOf(std::size_t offset) const {
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
    const std::size_t line = static_cast<std::size_t>(it - line_starts_.begin());
    const std::size_t start = line_starts_[line - 1];
    return {static_cast<int>(line), static_cast<int>(offset - start + 1)};
  }
  // valid UTF-8 throughout, and where each line starts
  void CheckEncoding() {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text_.size();) {
      const std::size_t n = Utf8Length(text_.substr(i));
      if (n == 0) Fail(i, "the text is not valid UTF-8");
      if (text_[i] == '\n') line_starts_.push_back(i + 1);
      i += n;
    }
  }

  // --- characters
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek(std::size_t ahead = 0) const { return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0'; }
  bool Ahead(std::string_view s) const { return text_.substr(pos_, s.size()) == s; }
  void SkipSpace() {
    while (!AtEnd() && (Peek() == ' ' || Peek() == '\t')) ++pos_;
  }
  // "\n" or "\r\n" at pos_: its length, else 0 (a lone carriage return is no newline)
  std::size_t NewlineLength() const {
    if (Peek() == '\n') return 1;
    if (Peek() == '\r' && Peek(1) == '\n') return 2;
    return 0;
  }
  void SkipComment() {
    if (Peek() != '#') return;
    for (++pos_; !AtEnd() && Peek() != '\n'; ++pos_) {
      if (Peek() == '\r' && Peek(1) == '\n') break;
      if (IsControl(static_cast<unsigned char>(Peek()))) Fail(pos_, "a control character in a comment");
    }
  }
  // after a statement: spaces, a comment, then a newline or the end
  void EndOfLine() {
    SkipSpace();
    SkipComment();
    if (AtEnd()) return;
    const std::size_t n = NewlineLength();
    if (n == 0) {
      Fail(pos_, Peek() == '\r' ? "a carriage return not followed by a newline"
                                : fmt::format("expected the end of the line, found '{}'", Shown(pos_)));
    }
    pos_ += n;
  }
  // arrays may span lines with comments between their items
  void SkipSpaceNewlinesComments() {
    while (!AtEnd()) {
      SkipSpace();
      SkipComment();
      const std::size_t n = NewlineLength();
      if (n == 0) return;
      pos_ += n;
    }
  }
  // the character at `offset` as an error shows it, or the word it starts
  std::string Shown(std::size_t offset) const {
    std::size_t word = offset;
    while (word < text_.size() && word - offset < 24 && IsBareKeyChar(text_[word])) ++word;
    if (word > offset + 1) return std::string(text_.substr(offset, word - offset));
    const std::size_t n = offset < text_.size() ? std::max<std::size_t>(1, Utf8Length(text_.substr(offset))) : 0;
    const std::string_view c = text_.substr(offset, n);
    if (c.empty()) return "the end";
    if (IsControl(static_cast<unsigned char>(c[0]))) return fmt::format("\\x{:02x}", static_cast<unsigned char>(c[0]));
    return std::string(c);
  }

  // --- nodes
  std::int32_t NewNode(TomlKind kind, std::size_t offset, int depth) {
    if (depth > kMaxTomlNesting) {
      Fail(offset, fmt::format("arrays, tables and keys nested deeper than {} levels", kMaxTomlNesting));
    }
    Node n;
    n.kind = kind;
    n.depth = static_cast<std::int16_t>(depth);
    n.position = PositionOf(offset);
    doc_.nodes_.push_back(std::move(n));
    return static_cast<std::int32_t>(doc_.nodes_.size() - 1);
  }
  Node& At(std::int32_t i) { return doc_.nodes_[static_cast<std::size_t>(i)]; }
  std::int32_t Find(std::int32_t table, const std::string& key) {
    const auto& index = At(table).index;
    const auto it = index.find(key);
    return it == index.end() ? -1 : At(table).children[static_cast<std::size_t>(it->second)];
  }
  void Add(std::int32_t table, const KeyPart& key, std::int32_t child) {
    Node& t = At(table);
    t.index.emplace(key.name, static_cast<std::int32_t>(t.children.size()));
    t.children.push_back(child);
    t.keys.push_back(key.name);
    t.key_positions.push_back(PositionOf(key.offset));
  }
  std::int32_t NewTable(std::int32_t parent, const KeyPart& key, std::uint8_t flags) {
    const std::int32_t t = NewNode(TomlKind::kTable, key.offset, At(parent).depth + 1);
    At(t).flags = flags;
    Add(parent, key, t);
    return t;
  }
  static std::string Dotted(const std::vector<KeyPart>& path, std::size_t count) {
    std::string s;
    for (std::size_t i = 0; i < count; ++i) {
      if (i > 0) s += '.';
      s += path[i].name;
    }
    return s;
  }

  // --- keys
  std::vector<KeyPart> KeyPath() {
    std::vector<KeyPart> path;
    while (true) {
      SkipSpace();
      if (static_cast<int>(path.size()) >= kMaxTomlNesting) {
        Fail(pos_, fmt::format("a key of more than {} parts", kMaxTomlNesting));
      }
      path.push_back(SimpleKey());
      SkipSpace();
      if (Peek() != '.') return path;
      ++pos_;
    }
  }
  KeyPart SimpleKey() {
    const std::size_t start = pos_;
    if (Peek() == '"' || Peek() == '\'') {
      if (Ahead("\"\"\"") || Ahead("'''")) Fail(pos_, "a key cannot be a multi-line string");
      return {Peek() == '"' ? BasicString() : LiteralString(), start};
    }
    while (!AtEnd() && IsBareKeyChar(Peek())) ++pos_;
    if (pos_ == start) Fail(pos_, fmt::format("expected a key, found '{}'", Shown(pos_)));
    return {std::string(text_.substr(start, pos_ - start)), start};
  }

  // --- statements
  // `a.b.c = value` into `table`
  void KeyValue(std::int32_t table) {
    const std::vector<KeyPart> path = KeyPath();
    std::int32_t t = table;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const std::int32_t next = Find(t, path[i].name);
      if (next < 0) {
        t = NewTable(t, path[i], kByDottedKey);
        continue;
      }
      const Node& n = At(next);
      if (n.kind != TomlKind::kTable || (n.flags & (kByHeader | kFrozen)) != 0) {
        Fail(path[i].offset, fmt::format("{} is already defined{}", Dotted(path, i + 1),
                                         n.kind == TomlKind::kTable ? " as a table" : ""));
      }
      t = next;
    }
    const KeyPart& last = path.back();
    if (Find(t, last.name) >= 0) Fail(last.offset, fmt::format("{} is defined twice", Dotted(path, path.size())));
    SkipSpace();
    if (Peek() != '=') Fail(pos_, fmt::format("expected '=' after the key {}", Dotted(path, path.size())));
    ++pos_;
    SkipSpace();
    const std::int32_t v = Value(At(t).depth + 1);
    Add(t, last, v);
  }

  // [a.b] or [[a.b]]: the table that the following keys go into
  std::int32_t Header() {
    const std::size_t start = pos_;
    const bool array = Ahead("[[");
    pos_ += array ? 2 : 1;
    const std::vector<KeyPart> path = KeyPath();
    if (array ? !Ahead("]]") : Peek() != ']') {
      Fail(pos_, fmt::format("expected '{}' to close the table header", array ? "]]" : "]"));
    }
    pos_ += array ? 2 : 1;
    std::int32_t t = 0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) t = Descend(t, path, i);
    const KeyPart& last = path.back();
    const std::string name = Dotted(path, path.size());
    const std::int32_t existing = Find(t, last.name);
    if (array) {
      std::int32_t list = existing;
      if (list < 0) {
        list = NewNode(TomlKind::kArray, last.offset, At(t).depth + 1);
        At(list).flags = kArrayOfTables;
        Add(t, last, list);
      } else if (At(list).kind != TomlKind::kArray || (At(list).flags & kArrayOfTables) == 0) {
        Fail(start, fmt::format("[[{}]]: {} is already defined and is not an array of tables", name, name));
      }
      const std::int32_t element = NewNode(TomlKind::kTable, start, At(list).depth + 1);
      At(element).flags = kByHeader;
      At(list).children.push_back(element);
      return element;
    }
    if (existing < 0) return NewTable(t, last, kByHeader);
    Node& n = At(existing);
    if (n.kind != TomlKind::kTable) Fail(start, fmt::format("[{}]: {} is already defined as {}", name, name,
                                                           TomlKindName(n.kind)));
    if ((n.flags & (kByHeader | kByDottedKey | kFrozen)) != 0) {
      Fail(start, fmt::format("[{}]: the table is defined twice", name));
    }
    n.flags = kByHeader;
    return existing;
  }
  // one step of a header's path: into a table, making it if absent, or the last table of an
  // array of tables
  std::int32_t Descend(std::int32_t t, const std::vector<KeyPart>& path, std::size_t i) {
    const std::int32_t next = Find(t, path[i].name);
    if (next < 0) return NewTable(t, path[i], kImplicit);
    const Node& n = At(next);
    if (n.kind == TomlKind::kArray && (n.flags & kArrayOfTables) != 0) return n.children.back();
    if (n.kind != TomlKind::kTable || (n.flags & kFrozen) != 0) {
      Fail(path[i].offset, fmt::format("{} is already defined as {}", Dotted(path, i + 1),
                                       (n.flags & kFrozen) != 0 ? "an inline table" : TomlKindName(n.kind)));
    }
    return next;
  }

  // --- values
  std::int32_t Value(int depth) {
    const std::size_t start = pos_;
    const char c = Peek();
    if (c == '"' || c == '\'') {
      std::string s;
      if (Ahead("\"\"\"")) {
        s = MultilineBasicString();
      } else if (Ahead("'''")) {
        s = MultilineLiteralString();
      } else {
        s = c == '"' ? BasicString() : LiteralString();
      }
      const std::int32_t n = NewNode(TomlKind::kString, start, depth);
      At(n).text = std::move(s);
      return n;
    }
    if (c == '[') return Array(depth);
    if (c == '{') return InlineTable(depth);
    if (Ahead("true") && !IsBareKeyChar(Peek(4))) {
      pos_ += 4;
      const std::int32_t n = NewNode(TomlKind::kBoolean, start, depth);
      At(n).integer = 1;
      return n;
    }
    if (Ahead("false") && !IsBareKeyChar(Peek(5))) {
      pos_ += 5;
      return NewNode(TomlKind::kBoolean, start, depth);
    }
    if (IsDigit(c) || c == '+' || c == '-' || Ahead("inf") || Ahead("nan")) return NumberOrDatetime(depth);
    if (AtEnd() || NewlineLength() > 0 || c == '#') Fail(pos_, "expected a value");
    Fail(pos_, fmt::format("expected a value, found '{}' (strings are quoted)", Shown(pos_)));
  }

  std::int32_t Array(int depth) {
    const std::int32_t a = NewNode(TomlKind::kArray, pos_, depth);
    ++pos_;
    while (true) {
      SkipSpaceNewlinesComments();
      if (Peek() == ']') break;
      if (AtEnd()) Fail(pos_, "an array is not closed with ']'");
      const std::int32_t v = Value(depth + 1);
      At(a).children.push_back(v);
      SkipSpaceNewlinesComments();
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      if (Peek() != ']') Fail(pos_, fmt::format("expected ',' or ']' in an array, found '{}'", Shown(pos_)));
      break;
    }
    ++pos_;
    return a;
  }

  std::int32_t InlineTable(int depth) {
    // frozen once closed: nothing may add to it later, and nothing outside reaches its sub-tables
    const std::int32_t t = NewNode(TomlKind::kTable, pos_, depth);
    ++pos_;
    SkipSpace();
    if (Peek() == '}') {
      ++pos_;
      At(t).flags = kFrozen;
      return t;
    }
    while (true) {
      KeyValue(t);
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        SkipSpace();
        if (Peek() == '}') Fail(pos_, "a trailing ',' in an inline table");
        continue;
      }
      if (Peek() == '}') break;
      Fail(pos_, fmt::format("expected ',' or '}}' in an inline table (on one line), found '{}'", Shown(pos_)));
    }
    ++pos_;
    At(t).flags = kFrozen;
    return t;
  }

  // --- strings
  std::string BasicString() {
    const std::size_t start = pos_++;
    std::string out;
    while (true) {
      if (AtEnd() || NewlineLength() > 0 || Peek() == '\r') Fail(start, "a string is not closed on its line");
      const char c = Peek();
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c == '\\') {
        Escape(out);
      } else {
        if (IsControl(static_cast<unsigned char>(c))) Fail(pos_, "a control character in a string (escape it)");
        out += c;
        ++pos_;
      }
    }
  }
  std::string LiteralString() {
    const std::size_t start = pos_++;
    std::string out;
    while (true) {
      if (AtEnd() || NewlineLength() > 0 || Peek() == '\r') Fail(start, "a string is not closed on its line");
      const char c = Peek();
      if (c == '\'') {
        ++pos_;
        return out;
      }
      if (IsControl(static_cast<unsigned char>(c))) Fail(pos_, "a control character in a string");
      out += c;
      ++pos_;
    }
  }
  // the closing delimiter of a multi-line string: up to two quotes before it belong to the text
  bool CloseMultiline(char quote, std::string& out) {
    std::size_t run = 0;
    while (Peek(run) == quote) ++run;
    if (run < 3) return false;
    if (run > 5) Fail(pos_, "too many quotes at the end of a multi-line string");
    out.append(run - 3, quote);
    pos_ += run;
    return true;
  }
  void SkipFirstNewline() { pos_ += NewlineLength(); }
  std::string MultilineBasicString() {
    const std::size_t start = pos_;
    pos_ += 3;
    SkipFirstNewline();
    std::string out;
    while (true) {
      if (AtEnd()) Fail(start, "a multi-line string is not closed with \"\"\"");
      if (Peek() == '"' && CloseMultiline('"', out)) return out;
      const std::size_t nl = NewlineLength();
      if (nl > 0) {
        out += '\n';
        pos_ += nl;
      } else if (Peek() == '\\' && LineEndingBackslash()) {
        continue;
      } else if (Peek() == '\\') {
        Escape(out);
      } else {
        if (IsControl(static_cast<unsigned char>(Peek()))) Fail(pos_, "a control character in a string (escape it)");
        out += Peek();
        ++pos_;
      }
    }
  }
  // a backslash with only spaces after it on its line joins the next non-blank text
  bool LineEndingBackslash() {
    std::size_t i = pos_ + 1;
    while (i < text_.size() && (text_[i] == ' ' || text_[i] == '\t')) ++i;
    const std::string_view rest = text_.substr(i);
    if (!(rest.starts_with("\n") || rest.starts_with("\r\n"))) return false;
    pos_ = i;
    while (!AtEnd()) {
      const std::size_t nl = NewlineLength();
      if (nl > 0) {
        pos_ += nl;
      } else if (Peek() == ' ' || Peek() == '\t') {
        ++pos_;
      } else {
        break;
      }
    }
    return true;
  }
  std::string MultilineLiteralString() {
    const std::size_t start = pos_;
    pos_ += 3;
    SkipFirstNewline();
    std::string out;
    while (true) {
      if (AtEnd()) Fail(start, "a multi-line string is not closed with '''");
      if (Peek() == '\'' && CloseMultiline('\'', out)) return out;
      const std::size_t nl = NewlineLength();
      if (nl > 0) {
        out += '\n';
        pos_ += nl;
      } else {
        if (IsControl(static_cast<unsigned char>(Peek()))) Fail(pos_, "a control character in a string");
        out += Peek();
        ++pos_;
      }
    }
  }
  void Escape(std::string& out) {
    const std::size_t start = pos_;
    const char c = Peek(1);
    pos_ += 2;
    switch (c) {
      case 'b':
        out += '\b';
        return;
      case 't':
        out += '\t';
        return;
      case 'n':
        out += '\n';
        return;
      case 'f':
        out += '\f';
        return;
      case 'r':
        out += '\r';
        return;
      case '"':
        out += '"';
        return;
      case '\\':
        out += '\\';
        return;
      case 'u':
      case 'U': {
        const std::size_t digits = c == 'u' ? 4 : 8;
        std::uint32_t cp = 0;
        for (std::size_t i = 0; i < digits; ++i, ++pos_) {
          const char h = Peek();
          const int v = IsDigit(h) ? h - '0' : (h >= 'a' && h <= 'f') ? h - 'a' + 10 : (h >= 'A' && h <= 'F') ? h - 'A' + 10 : -1;
          if (v < 0) Fail(start, fmt::format("\\{} needs {} hexadecimal digits", c, digits));
          cp = cp * 16 + static_cast<std::uint32_t>(v);
        }
        if (cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) Fail(start, "the escape is not a Unicode scalar value");
        AppendUtf8(out, cp);
        return;
      }
      default:
        Fail(start, fmt::format("unknown escape '\\{}'", Shown(start + 1)));
    }
  }

  // --- numbers and date-times
  std::int32_t NumberOrDatetime(int depth) {
    const std::size_t start = pos_;
    while (!AtEnd() && (IsBareKeyChar(Peek()) || Peek() == '+' || Peek() == '.' || Peek() == ':')) ++pos_;
    // a date and a time separated by a space: "1979-05-27 07:32:00"
    if (pos_ - start == 10 && text_[start + 4] == '-' && Peek() == ' ' && IsDigit(Peek(1)) && IsDigit(Peek(2)) &&
        Peek(3) == ':') {
      ++pos_;
      while (!AtEnd() && (IsBareKeyChar(Peek()) || Peek() == '+' || Peek() == '.' || Peek() == ':')) ++pos_;
    }
    const std::string_view token = text_.substr(start, pos_ - start);
    if (IsDatetime(token)) {
      const std::int32_t n = NewNode(TomlKind::kDatetime, start, depth);
      At(n).text = std::string(token);
      return n;
    }
    std::string_view body = token;
    const bool negative = body.starts_with('-');
    const bool sign = negative || body.starts_with('+');
    if (sign) body.remove_prefix(1);
    if (body == "inf" || body == "nan") {
      const std::int32_t n = NewNode(TomlKind::kFloat, start, depth);
      const double v = body == "inf" ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
      At(n).number = negative ? -v : v;
      return n;
    }
    if (body.size() > 2 && body[0] == '0' && (body[1] == 'x' || body[1] == 'o' || body[1] == 'b')) {
      if (sign) Fail(start, fmt::format("'{}': a hexadecimal, octal or binary integer has no sign", token));
      const int base = body[1] == 'x' ? 16 : body[1] == 'o' ? 8 : 2;
      const std::string digits = Digits(body.substr(2), start, token, base);
      std::uint64_t u = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), u, base);
      if (ec != std::errc() || end != digits.data() + digits.size() ||
          u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        Fail(start, fmt::format("'{}' is out of the range of a 64-bit integer", token));
      }
      const std::int32_t n = NewNode(TomlKind::kInteger, start, depth);
      At(n).integer = static_cast<std::int64_t>(u);
      return n;
    }
    const bool is_float = body.find_first_of(".eE") != std::string_view::npos;
    std::string clean = negative ? "-" : "";
    clean += is_float ? FloatDigits(body, start, token) : Digits(body, start, token, 10);
    if (!is_float && clean.size() > (negative ? 2u : 1u) && clean[negative ? 1 : 0] == '0') {
      Fail(start, fmt::format("'{}': an integer has no leading zeros", token));
    }
    if (is_float) {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(clean.data(), clean.data() + clean.size(), v);
      if (end != clean.data() + clean.size() || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
        Fail(start, fmt::format("'{}' is not a number", token));
      }
      if (ec == std::errc::result_out_of_range || !std::isfinite(v)) {
        Fail(start, fmt::format("'{}' is out of the range of a double", token));
      }
      const std::int32_t n = NewNode(TomlKind::kFloat, start, depth);
      At(n).number = v;
      return n;
    }
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(clean.data(), clean.data() + clean.size(), v);
    if (ec == std::errc::result_out_of_range) {
      Fail(start, fmt::format("'{}' is out of the range of a 64-bit integer", token));
    }
    if (ec != std::errc() || end != clean.data() + clean.size()) Fail(start, fmt::format("'{}' is not a number", token));
    const std::int32_t n = NewNode(TomlKind::kInteger, start, depth);
    At(n).integer = v;
    return n;
  }
  static bool IsDigitOf(char c, int base) {
    if (base == 16) return IsDigit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
    return c >= '0' && c < static_cast<char>('0' + base);
  }
  // digits with single underscores between them, the underscores removed
  std::string Digits(std::string_view s, std::size_t start, std::string_view token, int base) const {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '_' && i > 0 && i + 1 < s.size() && IsDigitOf(s[i - 1], base) && IsDigitOf(s[i + 1], base)) continue;
      if (!IsDigitOf(s[i], base)) Fail(start, fmt::format("'{}' is not a number", token));
      out += s[i];
    }
    if (out.empty()) Fail(start, fmt::format("'{}' is not a number", token));
    return out;
  }
  // integer part [. fraction] [e [sign] exponent], each part digits
  std::string FloatDigits(std::string_view s, std::size_t start, std::string_view token) const {
    const std::size_t e = s.find_first_of("eE");
    const std::string_view mantissa = s.substr(0, e);
    const std::size_t dot = mantissa.find('.');
    const std::string whole = Digits(mantissa.substr(0, dot), start, token, 10);
    if (whole.size() > 1 && whole[0] == '0') Fail(start, fmt::format("'{}': a number has no leading zeros", token));
    std::string out = whole;
    if (dot != std::string_view::npos) {
      out += '.';
      out += Digits(mantissa.substr(dot + 1), start, token, 10);
    }
    if (e != std::string_view::npos) {
      std::string_view exponent = s.substr(e + 1);
      out += 'e';
      if (exponent.starts_with('+') || exponent.starts_with('-')) {
        if (exponent[0] == '-') out += '-';
        exponent.remove_prefix(1);
      }
      out += Digits(exponent, start, token, 10);
    }
    return out;
  }
  // RFC 3339 as TOML takes it: a date, a time, or both, with an optional offset
  static bool IsDatetime(std::string_view t) {
    const auto num = [&t](std::size_t at, std::size_t n, int lo, int hi) {
      if (at + n > t.size()) return false;
      int v = 0;
      for (std::size_t i = at; i < at + n; ++i) {
        if (!IsDigit(t[i])) return false;
        v = v * 10 + (t[i] - '0');
      }
      return v >= lo && v <= hi;
    };
    const auto time = [&](std::size_t at) -> std::size_t {  // end of HH:MM:SS[.frac], or 0
      if (!(num(at, 2, 0, 23) && at + 2 < t.size() && t[at + 2] == ':' && num(at + 3, 2, 0, 59) &&
            at + 5 < t.size() && t[at + 5] == ':' && num(at + 6, 2, 0, 60))) {
        return 0;
      }
      std::size_t end = at + 8;
      if (end < t.size() && t[end] == '.') {
        const std::size_t f = ++end;
        while (end < t.size() && IsDigit(t[end])) ++end;
        if (end == f) return 0;
      }
      return end;
    };
    if (t.size() >= 8 && t[2] == ':') return time(0) == t.size();
    if (!(t.size() >= 10 && num(0, 4, 0, 9999) && t[4] == '-' && num(5, 2, 1, 12) && t[7] == '-' &&
          num(8, 2, 1, 31))) {
      return false;
    }
    if (t.size() == 10) return true;
    if (!(t[10] == 'T' || t[10] == 't' || t[10] == ' ')) return false;
    std::size_t end = time(11);
    if (end == 0) return false;
    if (end == t.size()) return true;
    if ((t[end] == 'Z' || t[end] == 'z') && end + 1 == t.size()) return true;
    return (t[end] == '+' || t[end] == '-') && num(end + 1, 2, 0, 23) && end + 3 < t.size() && t[end + 3] == ':' &&
           num(end + 4, 2, 0, 59) && end + 6 == t.size();
  }

  std::string_view text_;
  const std::string& source_;
  TomlDocument& doc_;
  std::size_t pos_ = 0;
  std::vector<std::size_t> line_starts_;
};

TomlDocument TomlDocument::Parse(std::string_view text, const std::string& source) {
  TomlDocument doc;
  TomlParser(text, source, doc).Run();
  return doc;
}

// --- writing ----------------------------------------------------------------------

std::string TomlString(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (IsControl(c)) {
          out += fmt::format("\\u{:04x}", c);
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

}  // namespace sigel::config
