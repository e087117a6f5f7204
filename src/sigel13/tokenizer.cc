#include "src/sigel13/tokenizer.h"

#include <cctype>
#include <cstddef>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel::sigel13 {

namespace {

bool Space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
bool Digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool Alpha(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool Alnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }
bool StartsNumber(char c) { return Digit(c) || c == '-' || c == '+' || c == '.'; }

}  // namespace

std::vector<Token> Tokenize(std::string_view text, const std::string& source, const Lexicon& lexicon) {
  const auto in = [](std::string_view set, char c) { return set.find(c) != std::string_view::npos; };
  const auto next_is = [&](std::size_t i, char c) { return i + 1 < text.size() && text[i + 1] == c; };
  std::vector<Token> out;
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (Space(c) || in(lexicon.separators, c)) {
      ++i;
    } else if (c == '#' || (lexicon.c_comments && c == '/' && next_is(i, '/'))) {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (lexicon.c_comments && c == '/' && next_is(i, '*')) {
      const int start = line;
      for (i += 2; i + 1 < text.size() && !(text[i] == '*' && text[i + 1] == '/'); ++i) line += text[i] == '\n';
      if (i + 1 >= text.size()) throw InputError(fmt::format("{}:{}: a comment is not closed", source, start));
      i += 2;
    } else if (c == '"') {
      const int start = line;
      std::string s;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (lexicon.string_escapes && text[i] == '\\' && i + 1 < text.size()) ++i;
        if (text[i] == '\n') {
          if (!lexicon.string_escapes) break;
          ++line;
        }
        s += text[i];
      }
      if (i >= text.size() || text[i] != '"') {
        throw InputError(fmt::format("{}:{}: a string is not closed", source, start));
      }
      ++i;
      out.push_back({Token::kString, std::move(s), start});
    } else if (in(lexicon.punctuation, c)) {
      out.push_back({Token::kPunct, std::string(1, c), line});
      ++i;
    } else if (lexicon.free_words) {
      std::size_t j = i;
      while (j < text.size() && !Space(text[j]) && !in(lexicon.separators, text[j]) &&
             !in(lexicon.punctuation, text[j]) && text[j] != '#' && text[j] != '"')
        ++j;
      out.push_back({StartsNumber(c) ? Token::kNumber : Token::kWord, std::string(text.substr(i, j - i)), line});
      i = j;
    } else if (StartsNumber(c)) {
      // digits, letters and points, and a sign after an exponent's e
      std::size_t j = i + 1;
      while (j < text.size() && (Alnum(text[j]) || text[j] == '.' ||
                                 ((text[j] == '-' || text[j] == '+') && (text[j - 1] == 'e' || text[j - 1] == 'E'))))
        ++j;
      out.push_back({Token::kNumber, std::string(text.substr(i, j - i)), line});
      i = j;
    } else if (Alpha(c) || c == '_') {
      std::size_t j = i + 1;
      while (j < text.size() && (Alnum(text[j]) || text[j] == '_')) ++j;
      out.push_back({Token::kWord, std::string(text.substr(i, j - i)), line});
      i = j;
    } else {
      const bool printable = static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127;
      throw InputError(
          fmt::format("{}:{}: unexpected character {}", source, line,
                      printable ? fmt::format("'{}'", c) : fmt::format("\\x{:02x}", static_cast<unsigned char>(c))));
    }
  }
  out.push_back({Token::kEnd, "", line});
  return out;
}

}  // namespace sigel::sigel13
