#include "sigel/vm/machine.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "tests/vm/test_vm.h"

namespace sigel::vm {
namespace {

using testing::TestVm;
using testing::Width;

constexpr Ticks kMs = kTicksPerMillisecond;

// --- arithmetic and wrap-around --------------------------------------------

TEST(Machine, LoadWrapsImmediatesAtEveryWidth) {
  for (int bits = 1; bits <= 14; ++bits) {
    const int min = -(1 << (bits - 1));
    const int max = (1 << (bits - 1)) - 1;
    TestVm vm(fmt::format("LOAD 1,{}\nLOAD 2,{}\nLOAD 3,{}\nLOAD 4,-1\nLOAD 5,{}\n", max, max + 1, min - 1, 1 << bits),
              Width(bits));
    vm.Execute(5);
    EXPECT_EQ(vm.R(1), max) << bits;
    EXPECT_EQ(vm.R(2), min) << bits;  // max + 1 wraps to min
    EXPECT_EQ(vm.R(3), max) << bits;  // min - 1 wraps to max
    EXPECT_EQ(vm.R(4), -1) << bits;
    EXPECT_EQ(vm.R(5), 0) << bits;  // 2^w wraps to 0
  }
  // 15 bits: -32768 wraps to 0; at 16 bits every 16-bit operand is already in range
  TestVm vm15("LOAD 1,16384\nLOAD 2,-32768\nLOAD 3,-16385\n", Width(15));
  vm15.Execute(3);
  EXPECT_EQ(vm15.R(1), -16384);
  EXPECT_EQ(vm15.R(2), 0);
  EXPECT_EQ(vm15.R(3), 16383);
  TestVm vm16("LOAD 1,32767\nLOAD 2,-32768\n", Width(16));
  vm16.Execute(2);
  EXPECT_EQ(vm16.R(1), 32767);
  EXPECT_EQ(vm16.R(2), -32768);
}

TEST(Machine, SigelsLoadExample) {
  // SIGEL's example (docs/vm.md#instructions): LOAD -21060,18528 with 8 registers of 8 bits sets R4 to 96
  TestVm vm("LOAD -21060,18528\n");
  vm.Execute(1);
  EXPECT_EQ(vm.R(4), 96);
}

TEST(Machine, AddSubMulWrapAtEveryWidth) {
  for (int bits = 1; bits <= 16; ++bits) {
    const int min = -(1 << (bits - 1));
    const int max = (1 << (bits - 1)) - 1;
    // R1 = max, R2 = 1 (or -1 at width 1: the only nonzero value), R3 = min
    const int one = bits == 1 ? -1 : 1;
    TestVm vm(fmt::format("LOAD 1,{}\nLOAD 2,{}\nLOAD 3,{}\nCOPY 4,1\nSUB 4,2\nCOPY 5,3\nADD 5,2\nCOPY 6,3\nMUL 6,3\n"
                          "COPY 7,1\nADD 7,1\n",
                          max, one, min),
              Width(bits));
    vm.Execute(11);
    EXPECT_EQ(vm.R(4), bits == 1 ? -1 : max - 1) << bits;  // width 1: 0 - (-1) = 1 wraps to -1
    EXPECT_EQ(vm.R(5), bits == 1 ? 0 : min + 1) << bits;   // width 1: -1 + -1 = -2 wraps to 0
    EXPECT_EQ(vm.R(6), bits == 1 ? -1 : 0) << bits;        // min * min = 2^(2w-2): 0 for w > 1, 1 -> -1 at w = 1
    EXPECT_EQ(vm.R(7), bits == 1 ? 0 : -2) << bits;        // max + max wraps to -2
  }
}

TEST(Machine, MulWrapsTheProduct) {
  TestVm vm("LOAD 1,100\nLOAD 2,3\nMUL 1,2\nLOAD 3,-128\nLOAD 4,-1\nMUL 3,4\n");
  vm.Execute(6);
  EXPECT_EQ(vm.R(1), 44);    // 300 - 256
  EXPECT_EQ(vm.R(3), -128);  // 128 wraps
}

TEST(Machine, DivTruncatesAndHandlesZeroAndMinusOne) {
  TestVm vm(
      "LOAD 1,-7\nLOAD 2,2\nDIV 1,2\n"     // -3 (toward zero)
      "LOAD 3,99\nDIV 3,0\n"               // R0 = 0: result 0
      "LOAD 4,-128\nLOAD 5,-1\nDIV 4,5\n"  // 128 wraps to -128
      "LOAD 6,7\nDIV 6,5\n");              // -7
  vm.Execute(10);
  EXPECT_EQ(vm.R(1), -3);
  EXPECT_EQ(vm.R(3), 0);
  EXPECT_EQ(vm.R(4), -128);
  EXPECT_EQ(vm.R(6), -7);
}

TEST(Machine, DivMinByMinusOneWrapsAtEveryWidth) {
  for (int bits = 2; bits <= 16; ++bits) {
    const int min = -(1 << (bits - 1));
    TestVm vm(fmt::format("LOAD 1,{}\nLOAD 2,-1\nDIV 1,2\n", min), Width(bits));
    vm.Execute(3);
    EXPECT_EQ(vm.R(1), min) << bits;
  }
}

TEST(Machine, ModIsTheResidueModuloTheAbsoluteDivisor) {
  TestVm vm(
      "LOAD 1,-7\nLOAD 2,3\nMOD 1,2\n"       // 2
      "LOAD 3,-6\nMOD 3,2\n"                 // 0 (SIGEL 1.3 gave 3 here)
      "LOAD 4,7\nLOAD 5,-3\nMOD 4,5\n"       // 1
      "LOAD 6,99\nMOD 6,0\n"                 // by zero: 0
      "LOAD 7,-128\nLOAD 2,-1\nMOD 7,2\n"    // by -1: 0
      "LOAD 1,-1\nLOAD 2,-128\nMOD 1,2\n");  // -1 mod 128 = 127
  vm.Execute(16);
  EXPECT_EQ(vm.R(3), 0);
  EXPECT_EQ(vm.R(4), 1);
  EXPECT_EQ(vm.R(6), 0);
  EXPECT_EQ(vm.R(7), 0);
  EXPECT_EQ(vm.R(1), 127);
}

TEST(Machine, ModOfNegativeValue) {
  TestVm vm("LOAD 1,-7\nLOAD 2,3\nMOD 1,2\n");
  vm.Execute(3);
  EXPECT_EQ(vm.R(1), 2);
}

TEST(Machine, CopyMinMax) {
  TestVm vm("LOAD 1,-5\nLOAD 2,9\nCOPY 3,1\nMIN 3,2\nCOPY 4,1\nMAX 4,2\nCOPY 5,2\nMIN 5,1\n");
  vm.Execute(8);
  EXPECT_EQ(vm.R(3), -5);
  EXPECT_EQ(vm.R(4), 9);
  EXPECT_EQ(vm.R(5), -5);
}

TEST(Machine, OperandsAreRegistersModuloTheCount) {
  // SIGEL's example (docs/vm.md#instructions): SUB 28805,-11782 with 8 registers is SUB 5,2
  TestVm vm("LOAD 5,10\nLOAD 2,3\nSUB 28805,-11782\n");
  vm.Execute(3);
  EXPECT_EQ(vm.R(5), 7);
  EXPECT_EQ(RegisterIndex(-11782, 8), 2);
  EXPECT_EQ(RegisterIndex(28805, 8), 5);
  EXPECT_EQ(RegisterIndex(-1, 3), 2);  // mathematical modulo also for counts that are no power of two
  TestVm one("LOAD 7,5\nADD -3,12\n", Width(8, 1));
  one.Execute(2);
  EXPECT_EQ(one.R(0), 10);  // every designator is R0
}

// --- compare and jump -------------------------------------------------------

TEST(Machine, CmpSetsFlagForLessOrEqualAndItPersists) {
  TestVm vm("LOAD 1,3\nLOAD 2,3\nCMP 1,2\nNOP\nLOAD 2,2\nCMP 1,2\n");
  vm.Execute(4);
  EXPECT_TRUE(vm.machine.flag());  // 3 <= 3, kept over the NOP
  vm.Execute(2);
  EXPECT_FALSE(vm.machine.flag());  // 3 <= 2 is false
}

// the line a 5-line program runs after its JMP at line 0, taken with offset k
std::uint32_t LineAfterJump(int k) {
  TestVm vm(fmt::format("JMP {}\nNOP\nNOP\nNOP\nNOP\n", k));
  // a fresh machine has flag false: first check that it falls through
  vm.Execute(1);
  EXPECT_EQ(vm.machine.pc(), 1u);
  TestVm taken(fmt::format("CMP 0,0\nJMP {}\nNOP\nNOP\nNOP\nNOP\n", k));
  taken.Execute(2);
  return taken.machine.pc();
}

TEST(Machine, JmpOffsetsWrapPastBothEnds) {
  // 6-line program, JMP at line 1: target = (1 + 1 + k) mod 6
  EXPECT_EQ(LineAfterJump(0), 2u);
  EXPECT_EQ(LineAfterJump(3), 5u);
  EXPECT_EQ(LineAfterJump(4), 0u);   // past the end
  EXPECT_EQ(LineAfterJump(10), 0u);  // 12 mod 6
  EXPECT_EQ(LineAfterJump(-2), 0u);  // to the start
  EXPECT_EQ(LineAfterJump(-3), 5u);  // past the start: -1 mod 6
  EXPECT_EQ(LineAfterJump(-32768), static_cast<std::uint32_t>(((2 - 32768) % 6 + 6) % 6));
  EXPECT_EQ(LineAfterJump(32767), static_cast<std::uint32_t>((2 + 32767) % 6));
}

TEST(Machine, ProgramCounterLoops) {
  TestVm vm("LOAD 1,1\nADD 2,1\n");
  vm.Execute(10);
  EXPECT_EQ(vm.R(2), 5);
  EXPECT_EQ(vm.machine.pc(), 0u);
}

// --- time -------------------------------------------------------------------

TEST(Machine, InstructionsRunWhileBudgetRemainsAndOvershootCarries) {
  ControllerDef def;
  def.instruction_time = 0.003;
  TestVm vm("ADD 1,1\n", def);
  std::vector<std::uint64_t> executed;
  for (int step = 0; step < 6; ++step) {
    vm.Run(2 * kMs);
    executed.push_back(vm.machine.executed());
  }
  // starts at 0, 3, 6, 9, 12 ms; steps cover [0,2) [2,4) [4,6) [6,8) [8,10) [10,12)
  EXPECT_EQ(executed, (std::vector<std::uint64_t>{1, 2, 2, 3, 4, 4}));
  EXPECT_EQ(vm.machine.next_start(), 12 * kMs);
}

TEST(Machine, MoveBlocksForMoveTime) {
  TestVm vm("MOVE 0\n");
  std::vector<ActuatorCommand> all;
  for (int step = 0; step < 500; ++step) {  // 1 s of 2 ms steps
    for (const auto& c : vm.Run(2 * kMs, {}, 1)) all.push_back(c);
  }
  ASSERT_EQ(all.size(), 10u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].time, static_cast<Ticks>(i) * 100 * kMs);
}

TEST(Machine, DelayWaitsAbsoluteRegisterMillisecondsUpToTheCap) {
  ControllerDef def = Width(16);
  def.max_delay_ms = 50;
  TestVm vm("LOAD 1,-30\nDELAY 1\nLOAD 1,30000\nDELAY 1\nNOP\n", def);
  vm.Execute(2);
  EXPECT_EQ(vm.machine.next_start(), (2 + 30) * kMs);           // |-30| ms on top of DELAY's own 1 ms
  vm.Run(32 * kMs);                                             // the LOAD at 32 ms and the DELAY at 33 ms
  EXPECT_EQ(vm.machine.next_start(), (2 + 30 + 2 + 50) * kMs);  // capped at 50 ms
  ControllerDef zero = def;
  zero.max_delay_ms = 0;
  TestVm capped("LOAD 1,100\nDELAY 1\n", zero);
  capped.Execute(2);
  EXPECT_EQ(capped.machine.next_start(), 2 * kMs);
}

TEST(Machine, EmptyProgramDoesNothing) {
  TestVm vm("# nothing\n");
  EXPECT_TRUE(vm.Run(kTicksPerSecond, {0.5}, 3).empty());
  EXPECT_EQ(vm.machine.executed(), 0u);
  EXPECT_EQ(vm.machine.now(), kTicksPerSecond);
}

// --- sense and move ---------------------------------------------------------

TEST(Machine, SenseScalesReadingsToTheRegisterRange) {
  EXPECT_EQ(SensorToRegister(0.0, 8), -128);
  EXPECT_EQ(SensorToRegister(1.0, 8), 127);  // no wrap at the top (SIGEL 1.3 read -128 here)
  EXPECT_EQ(SensorToRegister(0.5, 8), -1);   // floor(127.5) - 128
  EXPECT_EQ(SensorToRegister(-3.0, 8), -128);
  EXPECT_EQ(SensorToRegister(7.0, 8), 127);
  EXPECT_EQ(SensorToRegister(std::nan(""), 8), -128);
  EXPECT_EQ(SensorToRegister(std::numeric_limits<double>::infinity(), 16), 32767);
  EXPECT_EQ(SensorToRegister(1.0, 1), 0);
  EXPECT_EQ(SensorToRegister(0.99, 1), -1);
}

TEST(Machine, SenseWritesR0FromChannelModuloCount) {
  // R1 = -1: channel -1 mod 3 = 2; R2 = 4: channel 1
  TestVm vm("LOAD 1,-1\nSENSE 1\nCOPY 3,0\nLOAD 2,4\nSENSE 2\n");
  vm.Execute(5, {0.0, 1.0, 0.5});
  EXPECT_EQ(vm.R(3), -1);
  EXPECT_EQ(vm.R(0), 127);
}

TEST(Machine, SenseWithNoSensorsLeavesR0AndChargesTime) {
  TestVm vm("LOAD 0,42\nSENSE 0\n");
  vm.Execute(2, {});
  EXPECT_EQ(vm.R(0), 42);
  EXPECT_EQ(vm.machine.executed(), 2u);
  EXPECT_EQ(vm.machine.next_start(), 2 * kMs);
}

TEST(Machine, MoveMapsR0OntoMinusOneToOne) {
  EXPECT_DOUBLE_EQ(RegisterToCommand(127, 8), 1.0);
  EXPECT_DOUBLE_EQ(RegisterToCommand(-127, 8), -1.0);
  EXPECT_DOUBLE_EQ(RegisterToCommand(-128, 8), -1.0);  // clamped
  EXPECT_DOUBLE_EQ(RegisterToCommand(0, 8), 0.0);
  EXPECT_DOUBLE_EQ(RegisterToCommand(64, 8), 64.0 / 127.0);
  EXPECT_DOUBLE_EQ(RegisterToCommand(-1, 1), -1.0);
  EXPECT_DOUBLE_EQ(RegisterToCommand(1, 2), 1.0);
}

TEST(Machine, MoveDrivesActuatorModuloCountAtItsStartTime) {
  ControllerDef def;
  def.move_time = 0.001;
  TestVm vm("LOAD 0,127\nLOAD 1,-1\nMOVE 1\nLOAD 0,-64\nLOAD 2,7\nMOVE 2\n", def);
  const auto commands = vm.Run(6 * kMs, {}, 3);
  ASSERT_EQ(commands.size(), 2u);
  EXPECT_EQ(commands[0], (ActuatorCommand{2, 1.0, 2 * kMs}));
  EXPECT_EQ(commands[1], (ActuatorCommand{1, -64.0 / 127.0, 5 * kMs}));
}

TEST(Machine, MoveWithNoActuatorsIssuesNothingButTakesTime) {
  TestVm vm("MOVE 0\n");
  EXPECT_TRUE(vm.Run(kTicksPerSecond, {}, 0).empty());
  EXPECT_EQ(vm.machine.executed(), 10u);
}

TEST(Machine, CommandCapacityBoundsEveryRun) {
  ControllerDef def;
  def.move_time = 0.001;
  def.instruction_time = 0.001;
  TestVm vm("MOVE 0\n", def);
  EXPECT_EQ(vm.decoded.MaxCommandsPerRun(10 * kMs), 10u);
  EXPECT_EQ(vm.Run(10 * kMs, {}, 1).size(), 10u);
  EXPECT_EQ(vm.decoded.MaxCommandsPerRun(10 * kMs + 1), 11u);
  EXPECT_EQ(vm.decoded.MaxCommandsPerRun(0), 0u);
}

// --- decoding ---------------------------------------------------------------

TEST(Machine, DecodeRejectsInstructionsTheLanguageForbids) {
  ControllerDef def;
  def.language = Language::SigelWalking();
  try {
    Decode(ParseProgram("ADD 1,2\nMOVE 3\nJMP 4\n"), def);
    FAIL() << "JMP is not allowed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3: JMP is not allowed"), std::string::npos) << e.what();
  }
}

TEST(Machine, ResetRestoresTheInitialState) {
  TestVm vm("LOAD 1,5\nCMP 0,1\nADD 2,1\n");
  vm.Execute(5);
  vm.machine.Reset(vm.decoded);
  EXPECT_EQ(vm.R(1), 0);
  EXPECT_EQ(vm.R(2), 0);
  EXPECT_FALSE(vm.machine.flag());
  EXPECT_EQ(vm.machine.pc(), 0u);
  EXPECT_EQ(vm.machine.now(), 0);
  EXPECT_EQ(vm.machine.executed(), 0u);
}

}  // namespace
}  // namespace sigel::vm
