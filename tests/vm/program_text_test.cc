#include "sigel/vm/program_text.h"

#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/common/rng.h"
#include "sigel/vm/program_generator.h"

namespace sigel::vm {
namespace {

TEST(ProgramText, ParsesSigelLinesCommentsAndBlankLines) {
  const Program p = ParseProgram(
      "# a comment\n"
      "SUB 28805,-11782\n"
      "\n"
      "  load   -21060 , +18528   # trailing comment\r\n"
      "Move 3\n"
      "nop\n"
      "JMP -4");
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p.code[0], (Instruction{Opcode::kSub, 28805, -11782}));
  EXPECT_EQ(p.code[1], (Instruction{Opcode::kLoad, -21060, 18528}));
  EXPECT_EQ(p.code[2], (Instruction{Opcode::kMove, 3, 0}));
  EXPECT_EQ(p.code[3], (Instruction{Opcode::kNop, 0, 0}));
  EXPECT_EQ(p.code[4], (Instruction{Opcode::kJmp, -4, 0}));
}

TEST(ProgramText, EveryMnemonicParses) {
  for (Opcode op : kAllOpcodes) {
    Instruction ins{op, 0, 0};
    if (Arity(op) >= 1) ins.a = -17;
    if (Arity(op) == 2) ins.b = 23;
    const Program p = ParseProgram(FormatInstruction(ins));
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(p.code[0], ins) << Mnemonic(op);
  }
}

struct BadLine {
  const char* text;
  int line;
  int column;
  const char* message;
};

// names the case by its line number and message in test listings
void PrintTo(const BadLine& bad, std::ostream* os) { *os << bad.line << ":" << bad.column << " " << bad.message; }

class ProgramTextErrors : public ::testing::TestWithParam<BadLine> {};

TEST_P(ProgramTextErrors, NameLineAndColumn) {
  const BadLine& bad = GetParam();
  try {
    ParseProgram(bad.text, "walk.txt");
    FAIL() << "accepted: " << bad.text;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), bad.line) << e.what();
    EXPECT_EQ(e.column(), bad.column) << e.what();
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("walk.txt:", 0), 0u) << what;
    EXPECT_NE(what.find(bad.message), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ProgramTextErrors,
                         ::testing::Values(BadLine{"ADD 1,2\nFOO 1,2\n", 2, 1, "unknown instruction 'FOO'"},
                                           BadLine{"ADD 1 2\n", 1, 7, "expected ','"},
                                           BadLine{"ADD 1,\n", 1, 7, "expected second operand"},
                                           BadLine{"ADD\n", 1, 4, "expected first operand"},
                                           BadLine{"MOVE 1,2\n", 1, 7, "unexpected text after MOVE"},
                                           BadLine{"NOP 3\n", 1, 5, "unexpected text after NOP"},
                                           BadLine{"\n\n  LOAD 1,40000\n", 3, 10, "out of range"},
                                           BadLine{"JMP -99999999999999999999\n", 1, 5, "out of range"},
                                           BadLine{"SENSE x\n", 1, 7, "expected operand"},
                                           BadLine{"  42\n", 1, 3, "expected an instruction mnemonic"},
                                           BadLine{"ADD 1,2,3\n", 1, 8, "unexpected text"},
                                           BadLine{"MOVEX 1\n", 1, 1, "unknown instruction 'MOVEX'"}));

TEST(ProgramText, RoundTripOfRandomProgramsIsExact) {
  Rng rng(11);
  for (int i = 0; i < 500; ++i) {
    const Program p = RandomProgram(Language::AllInstructions(), 0, 200, rng);
    const std::string text = FormatProgram(p);
    const Program back = ParseProgram(text);
    ASSERT_EQ(back, p);
    ASSERT_EQ(FormatProgram(back), text);
  }
}

TEST(ProgramText, CanonicalTextReproducesExactly) {
  const std::string text = "SUB 28805,-11782\nLOAD -21060,18528\nMOVE 3\nNOP\nJMP -4\nDELAY 0\n";
  EXPECT_EQ(FormatProgram(ParseProgram(text)), text);
}

TEST(ProgramText, MarkedFormatCommentsIntronsOut) {
  const Program p = ParseProgram("LOAD 0,5\nNOP\nMOVE 1\n");
  const std::string marked = FormatProgramMarked(p, {true, false, true});
  EXPECT_EQ(marked, "LOAD 0,5\n# intron: NOP\nMOVE 1\n");
  // still a valid program: the introns are comments
  EXPECT_EQ(ParseProgram(marked).size(), 2u);
}

TEST(ProgramText, MissingFileNamesThePath) {
  try {
    LoadProgramFile("/nonexistent/walk.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/walk.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace sigel::vm
