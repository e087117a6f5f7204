// The scanner the two SIGEL 1.3 readers share (.rrb robots, VRML meshes): words, numbers, quoted
// strings and punctuation, each with its line; the `Lexicon` says what differs between the two
// grammars. Errors name the file and line.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sigel::sigel13 {

struct Token {
  enum Kind { kWord, kNumber, kString, kPunct, kEnd } kind = kEnd;
  std::string text;  // a string's text without its quotes; punctuation as its one character
  int line = 0;      // where the token starts

  bool Is(char punct) const { return kind == kPunct && text.size() == 1 && text[0] == punct; }
};

struct Lexicon {
  std::string_view punctuation = {};  // characters that are tokens of their own
  std::string_view separators = {};   // characters skipped as white space is (VRML's commas)
  bool c_comments = false;       // `// …` and `/* … */` besides `# …`
  // VRML's strings: backslash escapes, and a string may span lines. Otherwise a string ends on its
  // line, as written.
  bool string_escapes = false;
  // VRML's words: any run of characters up to white space, a separator, punctuation, '#' or '"'.
  // Otherwise a word is [A-Za-z_][A-Za-z0-9_]* and any other character is an error.
  bool free_words = false;
};

// the tokens of `text`, ended by one kEnd; `source` names the file in errors
std::vector<Token> Tokenize(std::string_view text, const std::string& source, const Lexicon& lexicon);

}  // namespace sigel::sigel13
