#include "sigel/evo/variation.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/rng.h"
#include "sigel/vm/program_generator.h"

namespace sigel::evo {
namespace {

using vm::Program;

Program Numbered(int n, std::int16_t tag) {
  Program p;
  for (int i = 0; i < n; ++i) p.code.push_back({vm::Opcode::kLoad, tag, static_cast<std::int16_t>(i)});
  return p;
}

bool Allowed(const Program& p, const vm::Language& language) {
  return std::all_of(p.code.begin(), p.code.end(), [&](const vm::Instruction& i) { return language.Allows(i.op); });
}

TEST(Variation, OnePointCrossoverSwapsTails) {
  const vm::Language language = vm::Language::SigelWalking();
  Rng rng(1);
  for (int trial = 0; trial < 500; ++trial) {
    const Program a = Numbered(static_cast<int>(rng.Uniform(2, 60)), 1);
    const Program b = Numbered(static_cast<int>(rng.Uniform(2, 60)), 2);
    auto [c1, c2] = OnePointCrossover(a, b, {1, 1000}, language, rng);
    // child 1: a head of a, then a tail of b; child 2 the other way round, and all lines are kept
    ASSERT_EQ(c1.size() + c2.size(), a.size() + b.size());
    std::size_t head = 0;
    while (head < c1.size() && c1.code[head].a == 1) ++head;
    ASSERT_GE(head, 1u);
    ASSERT_LT(head, a.size());
    for (std::size_t i = 0; i < head; ++i) ASSERT_EQ(c1.code[i], a.code[i]);
    const std::size_t b_tail = c1.size() - head;
    for (std::size_t i = 0; i < b_tail; ++i) ASSERT_EQ(c1.code[head + i], b.code[b.size() - b_tail + i]);
    for (std::size_t i = 0; i < a.size() - head; ++i)
      ASSERT_EQ(c2.code[c2.size() - (a.size() - head) + i], a.code[head + i]);
  }
}

TEST(Variation, CrossoverRepairsLengths) {
  const vm::Language language = vm::Language::SigelWalking();
  Rng rng(2);
  for (int trial = 0; trial < 500; ++trial) {
    const Program a = vm::RandomProgram(language, 10, 100, rng);
    const Program b = vm::RandomProgram(language, 10, 100, rng);
    const LengthLimits limits{30, 60};
    auto [c1, c2] =
        rng.Below(2) == 0 ? OnePointCrossover(a, b, limits, language, rng) : SegmentSwap(a, b, limits, language, rng);
    for (const Program* c : {&c1, &c2}) {
      ASSERT_GE(c->size(), 30u);
      ASSERT_LE(c->size(), 60u);
      ASSERT_TRUE(Allowed(*c, language));  // padding draws from the language, never NOP
    }
  }
}

TEST(Variation, SegmentSwapExchangesShortSegments) {
  const vm::Language language = vm::Language::AllInstructions();
  Rng rng(3);
  const Program a = Numbered(100, 1);
  const Program b = Numbered(100, 2);
  for (int trial = 0; trial < 200; ++trial) {
    auto [c1, c2] = SegmentSwap(a, b, {1, 1000}, language, rng);
    const auto from_b = std::count_if(c1.code.begin(), c1.code.end(), [](const auto& i) { return i.a == 2; });
    const auto from_a = std::count_if(c2.code.begin(), c2.code.end(), [](const auto& i) { return i.a == 1; });
    EXPECT_GE(from_b, 1);
    EXPECT_LE(from_b, 11);  // 1 + Below(100 / 10 + 1)
    EXPECT_GE(from_a, 1);
    EXPECT_LE(from_a, 11);
  }
}

TEST(Variation, MutationChangesOneLineOrTheLengthByOne) {
  const vm::Language language = vm::Language::SigelWalking();
  Rng rng(4);
  int inserted = 0, deleted = 0, changed = 0, same = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Program p = vm::RandomProgram(language, 20, 40, rng);
    const Program m = Mutate(p, {10, 50}, language, rng);
    ASSERT_TRUE(Allowed(m, language));
    if (m.size() == p.size() + 1) {
      ++inserted;
    } else if (m.size() + 1 == p.size()) {
      ++deleted;
    } else {
      ASSERT_EQ(m.size(), p.size());
      int differ = 0;
      for (std::size_t i = 0; i < p.size(); ++i) differ += m.code[i] == p.code[i] ? 0 : 1;
      ASSERT_LE(differ, 1);
      (differ == 1 ? changed : same) += 1;
    }
    for (const auto& ins : m.code) {
      // unused operands stay 0, so programs print and compare canonically
      if (vm::Arity(ins.op) < 2) {
        ASSERT_EQ(ins.b, 0);
      }
    }
  }
  // the four kinds are equally likely: insert, delete, replace, modify (a redraw can equal the old line)
  EXPECT_NEAR(inserted, 1000, 150);
  EXPECT_NEAR(deleted, 1000, 150);
  EXPECT_NEAR(changed + same, 2000, 200);
  EXPECT_LT(same, 200);
}

TEST(Variation, MutationRespectsTheLengthLimits) {
  const vm::Language language = vm::Language::SigelWalking();
  Rng rng(5);
  const Program at_min = vm::RandomProgram(language, 10, 10, rng);
  const Program at_max = vm::RandomProgram(language, 12, 12, rng);
  for (int trial = 0; trial < 500; ++trial) {
    EXPECT_GE(Mutate(at_min, {10, 12}, language, rng).size(), 10u);
    EXPECT_LE(Mutate(at_max, {10, 12}, language, rng).size(), 12u);
  }
  EXPECT_EQ(Mutate(Program{}, {0, 5}, language, rng).size(), 1u);  // an empty program can only grow
}

TEST(Variation, ANewOpcodeDrawsTheOperandsItLacks) {
  // one-operand lines mutated in a language of two-operand instructions only: a line whose
  // opcode changed must get a drawn second operand, not keep the 0 it had
  vm::Language language = vm::Language::Empty();
  language.SetWeight(vm::Opcode::kAdd, 1);
  const Program parent{{{vm::Opcode::kMove, 5, 0}, {vm::Opcode::kMove, 7, 0}, {vm::Opcode::kMove, 9, 0}}};
  Rng rng(11);
  int changed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Program child = Mutate(parent, {3, 3}, language, rng);
    for (const vm::Instruction& ins : child.code) {
      if (ins.op != vm::Opcode::kAdd) continue;
      ++changed;
      EXPECT_NE(ins.b, 0) << "ADD " << ins.a << "," << ins.b;
    }
  }
  EXPECT_GT(changed, 50);
}

TEST(Variation, TheSameStreamGivesTheSameChild) {
  const vm::Language language = vm::Language::AllInstructions();
  Rng setup(6);
  const Program a = vm::RandomProgram(language, 50, 50, setup);
  const Program b = vm::RandomProgram(language, 50, 50, setup);
  Rng r1(42);
  Rng r2(42);
  EXPECT_EQ(Mutate(a, {1, 100}, language, r1), Mutate(a, {1, 100}, language, r2));
  EXPECT_EQ(OnePointCrossover(a, b, {1, 100}, language, r1), OnePointCrossover(a, b, {1, 100}, language, r2));
}

}  // namespace
}  // namespace sigel::evo
