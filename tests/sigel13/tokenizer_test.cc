#include "src/sigel13/tokenizer.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sigel/common/error.h"

namespace sigel::sigel13 {
namespace {

constexpr Lexicon kCLike{.punctuation = "{}(),;=", .c_comments = true};
constexpr Lexicon kFree{.punctuation = "{}[]", .separators = ",", .string_escapes = true, .free_words = true};

std::string Kinds(const std::vector<Token>& tokens) {
  std::string out;
  for (const Token& t : tokens) out += "wnsp."[t.kind];
  return out;
}

std::string ErrorOf(const std::string& text, const Lexicon& lexicon) {
  try {
    Tokenize(text, "f.txt", lexicon);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Tokenizer, WordsNumbersStringsAndPunctuationWithTheirLines) {
  const std::vector<Token> t = Tokenize("joint a { init -1.5e+2; } // x\n/* two\nlines */ \"s t\"", "f", kCLike);
  EXPECT_EQ(Kinds(t), "wwpwnpps.");
  EXPECT_EQ(t[4].text, "-1.5e+2");
  EXPECT_EQ(t[7].text, "s t");
  EXPECT_EQ(t[7].line, 3);
  EXPECT_TRUE(t[2].Is('{'));
  EXPECT_FALSE(t[0].Is('{'));
}

TEST(Tokenizer, TheLexiconSaysWhatDiffers) {
  // commas separate, words run to a delimiter, // is no comment, strings escape and span lines
  const std::vector<Token> t = Tokenize("a,b-c [1e-3,-.5] //x \"q\\\"\nr\" # c", "f", kFree);
  EXPECT_EQ(Kinds(t), "wwpnnpws.");
  EXPECT_EQ(t[1].text, "b-c");
  EXPECT_EQ(t[6].text, "//x");
  EXPECT_EQ(t[7].text, "q\"\nr");
  EXPECT_EQ(t[7].line, 1);  // where it starts
  EXPECT_EQ(t[8].line, 2);
}

TEST(Tokenizer, ErrorsNameTheFileAndLine) {
  EXPECT_EQ(ErrorOf("a\n@", kCLike), "f.txt:2: unexpected character '@'");
  EXPECT_EQ(ErrorOf("a\n\x01", kCLike), "f.txt:2: unexpected character \\x01");
  EXPECT_EQ(ErrorOf("\n\"open\nx\"", kCLike), "f.txt:2: a string is not closed");
  EXPECT_EQ(ErrorOf("\n/* open", kCLike), "f.txt:2: a comment is not closed");
  EXPECT_EQ(ErrorOf("\n\"open", kFree), "f.txt:2: a string is not closed");
  EXPECT_EQ(ErrorOf("@ ok", kFree), "");  // a word in VRML
}

}  // namespace
}  // namespace sigel::sigel13
