#include "sigel/vm/program_generator.h"

#include <array>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/rng.h"
#include "sigel/vm/program_text.h"

namespace sigel::vm {
namespace {

TEST(ProgramGenerator, SameSeedSameProgram) {
  Rng a(77);
  Rng b(77);
  const Program pa = RandomProgram(Language::AllInstructions(), 100, 1000, a);
  EXPECT_EQ(pa, RandomProgram(Language::AllInstructions(), 100, 1000, b));
  EXPECT_EQ(a, b);  // and the streams stay in step
  Rng c(78);
  EXPECT_NE(pa, RandomProgram(Language::AllInstructions(), 100, 1000, c));
}

TEST(ProgramGenerator, OutputIsPinnedAcrossMachines) {
  // the documented algorithm, run by an independent implementation of it for seed 1
  Rng rng(1);
  const Program p = RandomProgram(Language::SigelWalking(), 5, 8, rng);
  EXPECT_EQ(FormatProgram(p),
            "LOAD 4743,-6955\n"
            "DELAY -22811\n"
            "ADD -7604,23497\n"
            "LOAD 27684,29262\n"
            "MIN 10822,6396\n"
            "MAX -26850,-553\n"
            "ADD -27918,-2353\n");
}

TEST(ProgramGenerator, LengthsCoverTheInclusiveRange) {
  Rng rng(3);
  std::array<int, 4> seen{};
  for (int i = 0; i < 2000; ++i) {
    const Program p = RandomProgram(Language::AllInstructions(), 10, 13, rng);
    ASSERT_GE(p.size(), 10u);
    ASSERT_LE(p.size(), 13u);
    ++seen[p.size() - 10];
  }
  for (int count : seen) EXPECT_GT(count, 400);
  EXPECT_TRUE(RandomProgram(Language::AllInstructions(), 0, 0, rng).empty());
}

TEST(ProgramGenerator, OpcodesFollowTheWeightsAndOnlyAllowedAppear) {
  Language language = Language::Empty();
  language.SetWeight(Opcode::kMove, 1000);
  language.SetWeight(Opcode::kSense, 250);
  language.SetWeight(Opcode::kAdd, 750);
  Rng rng(4);
  std::array<int, kOpcodeCount> counts{};
  constexpr int kLines = 200000;
  const Program p = RandomProgram(language, kLines, kLines, rng);
  for (const Instruction& ins : p.code) ++counts[static_cast<std::size_t>(Index(ins.op))];
  EXPECT_NEAR(counts[Index(Opcode::kMove)], kLines / 2, 1500);
  EXPECT_NEAR(counts[Index(Opcode::kSense)], kLines / 8, 1000);
  EXPECT_NEAR(counts[Index(Opcode::kAdd)], kLines * 3 / 8, 1500);
  EXPECT_EQ(counts[Index(Opcode::kMove)] + counts[Index(Opcode::kSense)] + counts[Index(Opcode::kAdd)], kLines);
}

TEST(ProgramGenerator, OperandsAreInRangeAndUnusedOnesZero) {
  Rng rng(5);
  const Program p = RandomProgram(Language::AllInstructions(), 50000, 50000, rng);
  bool low = false;
  bool high = false;
  for (const Instruction& ins : p.code) {
    ASSERT_GE(ins.a, -kMaxGeneratedOperand);
    ASSERT_LE(ins.a, kMaxGeneratedOperand);
    ASSERT_GE(ins.b, -kMaxGeneratedOperand);
    ASSERT_LE(ins.b, kMaxGeneratedOperand);
    if (Arity(ins.op) < 2) {
      EXPECT_EQ(ins.b, 0);
    }
    if (Arity(ins.op) < 1) {
      EXPECT_EQ(ins.a, 0);
    }
    low |= ins.a < -31000;
    high |= ins.a > 31000;
  }
  EXPECT_TRUE(low && high);
}

}  // namespace
}  // namespace sigel::vm
