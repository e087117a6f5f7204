#include "sigel/vm/effective_code.h"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/rng.h"
#include "sigel/vm/machine.h"
#include "sigel/vm/program_generator.h"
#include "sigel/vm/program_text.h"

namespace sigel::vm {
namespace {

std::vector<bool> Effective(const char* text, int registers = 8) {
  return AnalyseEffectiveCode(ParseProgram(text), registers).effective;
}

TEST(EffectiveCode, UnreadRegistersAreIntrons) {
  // R2 is never read; R1 feeds R0, which MOVE reads
  EXPECT_EQ(Effective("LOAD 1,5\nLOAD 2,7\nCOPY 0,1\nMOVE 3\n"), (std::vector<bool>{true, false, true, true}));
}

TEST(EffectiveCode, OverwrittenValuesAreIntrons) {
  EXPECT_EQ(Effective("LOAD 0,5\nLOAD 0,6\nMOVE 1\n"), (std::vector<bool>{false, true, true}));
}

TEST(EffectiveCode, LivenessFlowsAroundTheLoop) {
  // the LOAD at the end feeds the MOVE of the next pass
  EXPECT_EQ(Effective("MOVE 1\nLOAD 0,5\n"), (std::vector<bool>{true, true}));
}

TEST(EffectiveCode, SenseDoesNotEndLivenessOfR0) {
  // with no sensors R0 keeps 5, so the LOAD matters
  EXPECT_EQ(Effective("LOAD 0,5\nSENSE 1\nMOVE 2\n"), (std::vector<bool>{true, true, true}));
  // a SENSE whose R0 nobody reads is an intron
  EXPECT_EQ(Effective("SENSE 1\nLOAD 0,1\nMOVE 2\n"), (std::vector<bool>{false, true, true}));
}

TEST(EffectiveCode, CompareMattersOnlyWithAJump) {
  EXPECT_EQ(Effective("CMP 1,2\nMOVE 0\n"), (std::vector<bool>{false, true}));
  EXPECT_EQ(Effective("LOAD 1,3\nCMP 1,2\nJMP 1\nMOVE 0\nNOP\n"), (std::vector<bool>{true, true, true, true, false}));
  // a jump to the next line changes nothing
  EXPECT_EQ(Effective("CMP 1,2\nJMP 0\nMOVE 0\n"), (std::vector<bool>{false, false, true}));
}

TEST(EffectiveCode, DelayAndItsOperandAreEffective) {
  EXPECT_EQ(Effective("LOAD 3,20\nDELAY 3\nNOP\n"), (std::vector<bool>{true, true, false}));
}

TEST(EffectiveCode, DesignatorsAreReducedByTheRegisterCount) {
  // with 4 registers R5 is R1, so the LOAD feeds the COPY
  EXPECT_EQ(Effective("LOAD 5,9\nCOPY 0,1\nMOVE 2\n", 4), (std::vector<bool>{true, true, true}));
  EXPECT_EQ(Effective("LOAD 5,9\nCOPY 0,1\nMOVE 2\n", 8), (std::vector<bool>{false, true, true}));
}

TEST(EffectiveCode, ProgramWithoutOutputIsAllIntrons) {
  const EffectiveCode e = AnalyseEffectiveCode(ParseProgram("ADD 1,2\nSENSE 0\nNOP\n"), 8);
  EXPECT_EQ(e.count, 0u);
  ControllerDef def;
  EXPECT_TRUE(DecodeEffective(ParseProgram("ADD 1,2\nSENSE 0\nNOP\n"), def).code.empty());
}

TEST(EffectiveCode, StrippedProgramKeepsCommandTimes) {
  ControllerDef def;
  def.move_time = 0.01;
  const Program p = ParseProgram("NOP\nNOP\nLOAD 0,100\nADD 5,5\nMOVE 1\nNOP\nNOP\nNOP\n");
  const DecodedProgram stripped = DecodeEffective(p, def);
  ASSERT_EQ(stripped.code.size(), 2u);
  EXPECT_EQ(stripped.entry_delay, 2 * kTicksPerMillisecond);       // the two leading NOPs
  EXPECT_EQ(stripped.code[0].duration, 2 * kTicksPerMillisecond);  // LOAD + the ADD intron
  EXPECT_EQ(stripped.code[1].duration, 10 * kTicksPerMillisecond + 5 * kTicksPerMillisecond);
  EXPECT_EQ(stripped.source_line, (std::vector<std::uint32_t>{2, 4}));
}

// random controller settings, including uneven durations that do not divide the step
ControllerDef RandomDef(Rng& rng) {
  ControllerDef def;
  def.registers = static_cast<int>(rng.Uniform(1, 12));
  def.register_bits = static_cast<int>(rng.Uniform(1, 16));
  def.max_delay_ms = static_cast<int>(rng.Uniform(0, 40));
  def.instruction_time = static_cast<double>(rng.Uniform(1, 3000)) * 1e-6;
  def.move_time = static_cast<double>(rng.Uniform(1, 30000)) * 1e-6;
  def.language = Language::AllInstructions();
  // often make control flow dense, so that jumps land inside intron runs
  if (rng.Below(2) == 0) {
    def.language.SetWeight(Opcode::kCmp, 4000);
    def.language.SetWeight(Opcode::kJmp, 4000);
  }
  return def;
}

std::vector<ActuatorCommand> Trace(const DecodedProgram& program, const std::vector<std::vector<double>>& sensors,
                                   int actuators, Ticks step) {
  Machine machine;
  machine.Reset(program);
  std::vector<ActuatorCommand> all;
  std::vector<ActuatorCommand> buffer(program.MaxCommandsPerRun(step));
  for (const auto& reading : sensors) {
    const std::size_t n = machine.Run(program, step, reading, actuators, buffer);
    all.insert(all.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return all;
}

TEST(EffectiveCode, StrippingNeverChangesAnyCommandOrItsTiming) {
  Rng rng(2024);
  std::size_t lines = 0;
  std::size_t kept = 0;
  std::size_t commands = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const ControllerDef def = RandomDef(rng);
    const Program program = RandomProgram(def.language, 1, 120, rng);
    const auto channels = static_cast<std::size_t>(rng.Uniform(0, 4));
    const int actuators = static_cast<int>(rng.Uniform(0, 4));
    const Ticks step = rng.Uniform(500'000, 10'000'000);
    std::vector<std::vector<double>> sensors(600, std::vector<double>(channels));
    for (auto& reading : sensors) {
      for (double& s : reading) s = rng.Unit();
    }
    const DecodedProgram full = Decode(program, def);
    const DecodedProgram stripped = DecodeEffective(program, def);
    const auto expected = Trace(full, sensors, actuators, step);
    ASSERT_EQ(Trace(stripped, sensors, actuators, step), expected)
        << "trial " << trial << "\n"
        << FormatProgramMarked(program, AnalyseEffectiveCode(program, def.registers).effective);
    lines += program.size();
    kept += stripped.code.size();
    commands += expected.size();
  }
  // the property must not hold vacuously: introns were stripped and commands were issued
  EXPECT_LT(kept, lines * 9 / 10);
  EXPECT_GT(commands, 10000u);
}

}  // namespace
}  // namespace sigel::vm
