// The sigel-1.3 compatibility profile (docs/vm.md#the-sigel-13-profile): one test per rule of its
// table where SIGEL 1.3 differs from sigel's own semantics, each stating the rule it reproduces, and
// the same program under both profiles where the difference shows.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/effective_code.h"
#include "sigel/vm/machine.h"
#include "sigel/vm/program_text.h"
#include "tests/vm/test_vm.h"

namespace sigel::vm {
namespace {

using testing::TestVm;

constexpr Ticks kMs = kTicksPerMillisecond;

ControllerDef Sigel13(ControllerDef def = {}) {
  def.compat = Compat::kSigel13;
  return def;
}

ControllerDef WithMoveTime(double seconds, ControllerDef def = {}) {
  def.move_time = seconds;
  return def;
}

// the actuators of every MOVE in `seconds`, run in steps of `step`
std::vector<int> MoveTargets(TestVm& vm, double seconds, Ticks step, int actuators, std::vector<double> sensors = {}) {
  std::vector<int> out;
  for (Ticks t = 0; t < SecondsToTicks(seconds); t += step) {
    for (const ActuatorCommand& c : vm.Run(step, sensors, actuators)) out.push_back(c.actuator);
  }
  return out;
}

// --- MOVE's actuator, SENSE's channel ----------------------------------------------------

TEST(Sigel13Profile, MoveSelectsDriveRPlusHalfRangeModN) {
  // SIGEL 1.3: drive (R[a] + 2^(w-1)) mod n, so that the register's minimum is drive 0
  const std::string text = "LOAD 1,-128\nMOVE 1\nLOAD 1,0\nMOVE 1\nLOAD 1,14\nMOVE 1\nLOAD 1,-3\nMOVE 1\n";
  TestVm sigel(text, Sigel13(WithMoveTime(0.001)));
  EXPECT_EQ(MoveTargets(sigel, 0.008, kMs, 18), (std::vector<int>{0, 128 % 18, 142 % 18, 125 % 18}));
  TestVm own(text, WithMoveTime(0.001));
  EXPECT_EQ(MoveTargets(own, 0.008, kMs, 18), (std::vector<int>{(-128 % 18 + 18) % 18, 0, 14, 15}));
}

TEST(Sigel13Profile, SenseSelectsSensorRPlusHalfRangeModN) {
  // SIGEL 1.3: sensor (R[a] + 2^(w-1)) mod n; sensor 0 reads 0, sensor 1 reads 1 (the top-of-range wrap)
  TestVm sigel("LOAD 1,-127\nSENSE 1\n", Sigel13());
  sigel.Execute(2, {0.0, 0.5, 0.0});
  EXPECT_EQ(sigel.R(0), 0);  // (-127 + 128) mod 3 = 1: s = 0.5 -> trunc(128 - 128) = 0
  TestVm own("LOAD 1,-127\nSENSE 1\n");
  own.Execute(2, {0.0, 0.5, 0.0});
  EXPECT_EQ(own.R(0), -128);  // -127 mod 3 = 2: s = 0 reads the minimum
}

// --- a reading's scaling ------------------------------------------------------------

TEST(Sigel13Profile, SensorScalingTruncatesOverTwoToTheWSteps) {
  // SIGEL 1.3: R0 <- wrap(int(s * 2^w - 2^(w-1))), truncated toward 0
  EXPECT_EQ(SensorToRegisterSigel13(0.0, 8), -128);
  EXPECT_EQ(SensorToRegisterSigel13(0.25, 8), -64);
  EXPECT_EQ(SensorToRegisterSigel13(0.498, 8), 0);   // -0.512 truncates up to 0
  EXPECT_EQ(SensorToRegisterSigel13(0.5039, 8), 0);  // 0.998 truncates down to 0
  EXPECT_EQ(SensorToRegisterSigel13(0.75, 8), 64);
  EXPECT_EQ(SensorToRegisterSigel13(0.999, 8), 127);
  EXPECT_EQ(SensorToRegisterSigel13(0.5, 3), 0);
  // sigel's own scaling uses 2^w - 1 steps and floors
  EXPECT_EQ(SensorToRegister(0.498, 8), -2);
}

TEST(Sigel13Profile, TopOfRangeWrapsToTheMinimum) {
  // SIGEL 1.3's "top-of-range bug": s = 1 gives 2^(w-1), which wraps to -2^(w-1): a joint at its maximal
  // stop reads as at its minimal one; sigel's own scaling reads it as the maximum
  for (int bits = 1; bits <= 16; ++bits) {
    EXPECT_EQ(SensorToRegisterSigel13(1.0, bits), -(1 << (bits - 1))) << bits;
    EXPECT_EQ(SensorToRegisterSigel13(2.0, bits), -(1 << (bits - 1))) << bits;  // clamped to 1 first
    EXPECT_EQ(SensorToRegister(1.0, bits), (1 << (bits - 1)) - 1) << bits;
  }
}

// --- MOD, JMP and register designators ---------------------------------------------------

TEST(Sigel13Profile, ModOfANegativeExactMultipleGivesTheModulus) {
  // SIGEL 1.3: for R[a] < 0 the result is m + (C remainder), so -8 mod 4 = 4 and -128 mod 128 = 128,
  // which wraps to -128 at 8 bits; sigel gives 0 for both
  const std::string text = "LOAD 1,-8\nLOAD 2,4\nMOD 1,2\nLOAD 3,-128\nLOAD 4,-128\nMOD 3,4\nLOAD 5,-7\nMOD 5,2\n";
  TestVm sigel(text, Sigel13());
  sigel.Execute(8);
  EXPECT_EQ(sigel.R(1), 4);
  EXPECT_EQ(sigel.R(3), -128);
  EXPECT_EQ(sigel.R(5), 1);  // not an exact multiple: both agree
  TestVm own(text);
  own.Execute(8);
  EXPECT_EQ(own.R(1), 0);
  EXPECT_EQ(own.R(3), 0);
  EXPECT_EQ(own.R(5), 1);
}

TEST(Sigel13Profile, JumpReflectsANegativeTarget) {
  // SIGEL 1.3: PC <- (PC + 1 + k) rem len with C's signed remainder, negated when negative
  EXPECT_EQ(JumpTarget(0, -5, 10, Compat::kSigel13), 4u);   // -4 -> 4
  EXPECT_EQ(JumpTarget(0, -5, 10, Compat::kNone), 6u);      // -4 -> 6, around the loop
  EXPECT_EQ(JumpTarget(2, -25, 10, Compat::kSigel13), 2u);  // -22 rem 10 = -2 -> 2
  EXPECT_EQ(JumpTarget(3, 8, 10, Compat::kSigel13), 2u);    // positive: the same in both
  EXPECT_EQ(JumpTarget(3, 8, 10, Compat::kNone), 2u);
  // on the machine: the taken jump at line 1 of five lands on (1 + 1 - 4) = -2, reflected to line 2
  // (SIGEL) or wrapped to line 3 (sigel)
  const std::string text = "CMP 0,0\nJMP -4\nLOAD 1,1\nLOAD 1,2\nLOAD 1,3\n";
  TestVm sigel(text, Sigel13());
  sigel.Execute(3);
  EXPECT_EQ(sigel.R(1), 1);
  TestVm own(text);
  own.Execute(3);
  EXPECT_EQ(own.R(1), 2);
}

TEST(Sigel13Profile, RegisterDesignatorsAreTakenUnsigned) {
  // SIGEL 1.3: operand mod registers with the operand as a 32-bit unsigned number: for 8 registers the
  // mathematical residue, for 6 registers (2^32 - 1) mod 6 = 3 where sigel has -1 mod 6 = 5
  EXPECT_EQ(RegisterIndex(-11782, 8, Compat::kSigel13), 2);
  EXPECT_EQ(RegisterIndex(28805, 8, Compat::kSigel13), 5);
  EXPECT_EQ(RegisterIndex(-1, 6, Compat::kSigel13), 3);
  EXPECT_EQ(RegisterIndex(-1, 6, Compat::kNone), 5);
}

// --- disallowed instructions ---------------------------------------------------------

TEST(Sigel13Profile, DisallowedInstructionsAreSkippedAtNoTime) {
  // SIGEL 1.3: a line whose mnemonic the language does not allow advances the PC and charges no time;
  // without the profile such a program is refused
  ControllerDef def = Sigel13();
  def.language = Language::SigelWalking();  // no JMP, no NOP
  const std::string text = "NOP\nNOP\nLOAD 1,5\nJMP 3\nADD 1,1\n";
  TestVm vm(text, def);
  EXPECT_EQ(vm.decoded.code.size(), 2u);  // LOAD and ADD
  vm.Execute(2);                          // 2 ms: exactly LOAD and ADD, the NOPs and the JMP took none
  EXPECT_EQ(vm.R(1), 10);
  ControllerDef own = def;
  own.compat = Compat::kNone;
  EXPECT_THROW(Decode(ParseProgram(text), own), InputError);
}

TEST(Sigel13Profile, AProgramOfOnlyDisallowedLinesIdlesInsteadOfHanging) {
  // in SIGEL 1.3 such a program never consumes time and hangs the evaluation; sigel runs it as
  // a program that does nothing
  ControllerDef def = Sigel13();
  def.language = Language::SigelWalking();
  TestVm vm("NOP\nJMP 1\nNOP\n", def);
  EXPECT_TRUE(vm.decoded.code.empty());
  EXPECT_TRUE(vm.Run(SecondsToTicks(1.0), {}, 4).empty());
  EXPECT_EQ(vm.machine.now(), SecondsToTicks(1.0));
}

TEST(Sigel13Profile, SkippedLinesDoNotCountForTheEffectiveCode) {
  // a disallowed COPY does not overwrite R1, so the LOAD before it stays effective
  ControllerDef def = Sigel13();
  def.language = Language::SigelWalking();
  def.language.SetWeight(Opcode::kCopy, 0);
  const Program p = ParseProgram("LOAD 1,5\nCOPY 1,2\nMOVE 1\n");
  const EffectiveCode e = AnalyseEffectiveCode(p, def);
  EXPECT_EQ(e.effective, (std::vector<bool>{true, false, true}));
  ControllerDef all = Sigel13();
  EXPECT_EQ(AnalyseEffectiveCode(p, all).effective, (std::vector<bool>{false, true, true}));
}

// --- the time account: the remainder rule -----------------------------------------------

TEST(Sigel13Profile, AnExactlyUsedUpBudgetReusesTheOldRemainder) {
  // SIGEL 1.3: the remainder is only rewritten when the budget ends strictly negative. With 1 ms
  // instructions, 2 ms steps and a DELAY of 1 ms (2 ms in all): the DELAY overdraws step 1 by
  // 1 ms; step 2 waits that 1 ms, runs one instruction and ends at exactly 0, so the 1 ms is
  // waited again in step 3, and so on: one instruction per step instead of two
  const std::string text = "LOAD 1,1\nDELAY 1\nADD 2,1\nADD 2,1\nADD 2,1\nADD 2,1\nADD 2,1\nADD 2,1\n";
  TestVm sigel(text, Sigel13());
  TestVm own(text);
  for (int step = 0; step < 4; ++step) {
    sigel.Run(2 * kMs);
    own.Run(2 * kMs);
  }
  // 8 ms: sigel's own runs LOAD, DELAY (2 ms), then 5 ADDs; SIGEL's rule only 3
  EXPECT_EQ(own.R(2), 5);
  EXPECT_EQ(sigel.R(2), 3);
  EXPECT_EQ(sigel.machine.next_start() - sigel.machine.now(), 1 * kMs);
}

TEST(Sigel13Profile, DelayIsCappedAtMaxDelayMsAsInSigelsOwnProfile) {
  // DELAY waits |R[a]| ms but at most controller.max_delay_ms, under both profiles: with 1 ms
  // instructions and a 3 ms cap, DELAY of 100 takes 4 ms in all, so a first step of 1 ms (LOAD)
  // and a second of 9 ms run DELAY, ADD, LOAD and DELAY again (SIGEL's account ends 1 ms overdrawn)
  for (const Compat compat : {Compat::kNone, Compat::kSigel13}) {
    ControllerDef def;
    def.compat = compat;
    def.max_delay_ms = 3;
    TestVm vm("LOAD 1,100\nDELAY 1\nADD 2,1\n", def);
    vm.Run(1 * kMs);
    vm.Run(9 * kMs);
    EXPECT_EQ(vm.R(2), 100) << CompatName(compat);  // uncapped, the DELAY would still be waiting
    EXPECT_EQ(vm.machine.next_start() - vm.machine.now(), 1 * kMs) << CompatName(compat);
  }
}

TEST(Sigel13Profile, ABudgetWithinTheRemainderRunsNothing) {
  // SIGEL 1.3: if the budget is at most the pending remainder, it is reduced and nothing executes
  TestVm vm("LOAD 0,100\nMOVE 1\nADD 2,0\n", Sigel13(WithMoveTime(0.01)));
  vm.Run(2 * kMs);  // LOAD, then MOVE overdraws by 10 ms - 1 ms
  const int before = vm.R(2);
  for (int i = 0; i < 4; ++i) vm.Run(2 * kMs);  // 8 ms of the 9 ms remainder
  EXPECT_EQ(vm.R(2), before);
  vm.Run(2 * kMs);  // the last 1 ms, then ADD
  EXPECT_EQ(vm.R(2), before + 100);
}

// --- [controller.durations] ---------------------------------------------------------------------

TEST(Sigel13Profile, PerInstructionDurationsWorkWithAndWithoutTheProfile) {
  for (const Compat compat : {Compat::kNone, Compat::kSigel13}) {
    ControllerDef def;
    def.compat = compat;
    def.durations[static_cast<std::size_t>(Index(Opcode::kMul))] = 0.005;
    def.durations[static_cast<std::size_t>(Index(Opcode::kMove))] = 0.25;
    TestVm vm("LOAD 1,3\nMUL 1,1\nADD 2,1\nMOVE 1\n", def);
    const auto first = vm.Run(6 * kMs, {}, 4);  // LOAD 1 ms, MUL 5 ms: ADD starts at 6 ms, not yet
    EXPECT_TRUE(first.empty());
    EXPECT_EQ(vm.R(1), 9);
    EXPECT_EQ(vm.R(2), 0);
    const auto second = vm.Run(2 * kMs, {}, 4);  // ADD, then MOVE at 7 ms
    ASSERT_EQ(second.size(), 1u);
    EXPECT_EQ(second[0].time, 7 * kMs);
    EXPECT_EQ(vm.decoded.move_duration, SecondsToTicks(0.25));  // the torque lasts MOVE's own duration
  }
}

// --- program text as SIGEL writes it --------------------------------------------------------------

TEST(Sigel13Profile, ProgramBlocksReadOneProgramEach) {
  const std::string pool =
      "POPULATIONSIZE=2\nNAME=17\nFITNESS=0.5\nPROGRAM BEGIN{\n       MOVE 3\n       LOAD 1,2\n}PROGRAM END;\n"
      "NAME=18\nHISTORY BEGIN{\nFitness (Elter 1)\n}HISTORY END;\nPROGRAM BEGIN{\n       ADD 1,2\n}PROGRAM END;\n";
  for (const Compat compat : {Compat::kNone, Compat::kSigel13}) {
    ControllerDef def;
    def.compat = compat;
    const std::vector<Program> programs = ParsePrograms(pool, "pool.pol", def);
    ASSERT_EQ(programs.size(), 2u);
    EXPECT_EQ(programs[0], ParseProgram("MOVE 3\nLOAD 1,2\n"));
    EXPECT_EQ(programs[1], ParseProgram("ADD 1,2\n"));
  }
}

TEST(Sigel13Profile, LinesAreReadAsSigelReadsThem) {
  // SIGEL 1.3 finds a mnemonic anywhere in the line, case-insensitive, in its own order with the
  // last found counting (MODADD reads as MOD), takes the operands after the line's first space,
  // and skips a line without a mnemonic
  const std::string text = "PROGRAM BEGIN{\n  move    3\n  ---\n       SUB 28805,  -11782\nMODADD 1,2\n}PROGRAM END;\n";
  const std::vector<Program> p = ParsePrograms(text, "x.ind", Sigel13());
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], ParseProgram("MOVE 3\nSUB 28805,-11782\nMOD 1,2\n"));
  // the operands are positional: text between the first space and the mnemonic is no number
  try {
    ParsePrograms("line 1: move 3\n", "x.ind", Sigel13());
    FAIL() << "SIGEL would read \"1: move 3\" as the operand";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("not a 32-bit integer"), std::string::npos) << e.what();
  }
  // the default profile stays strict: the skipped line is an error there
  try {
    ParsePrograms(text, "x.ind", ControllerDef{});
    FAIL() << "the default profile must stay strict";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(Sigel13Profile, BrokenBlocksNameTheirLine) {
  // each marker on a line of its own, every block closed, none inside another
  const auto line_of = [](const std::string& text, Compat compat) {
    ControllerDef def;
    def.compat = compat;
    try {
      ParsePrograms(text, "blocks", def);
    } catch (const ParseError& e) {
      return e.line();
    }
    return 0;
  };
  for (const Compat compat : {Compat::kNone, Compat::kSigel13}) {
    EXPECT_EQ(line_of("ADD 1,2\n}PROGRAM END;\n", compat), 2);                              // END without BEGIN
    EXPECT_EQ(line_of("PROGRAM BEGIN{ ADD 1,2\nMOVE 1\n}PROGRAM END;\n", compat), 1);       // text beside BEGIN{
    EXPECT_EQ(line_of("PROGRAM BEGIN{\nNOP\n}PROGRAM END; PROGRAM BEGIN{\n", compat), 3);   // both on one line
    EXPECT_EQ(line_of("PROGRAM BEGIN{\nNOP\nPROGRAM BEGIN{\n}PROGRAM END;\n", compat), 3);  // nested
    EXPECT_EQ(line_of("x\nPROGRAM BEGIN{\nNOP\n", compat), 2);                              // never closed
    EXPECT_EQ(line_of("PROGRAM BEGIN{\n}PROGRAM END;\n", compat), 1);                       // empty
  }
}

TEST(Sigel13Profile, OperandsBeyondInt16KeepTheirMeaning) {
  // SIGEL reads operands as 32-bit integers: a register designator selects (unsigned) operand mod
  // registers, a LOAD immediate is wrapped to the width, a JMP offset lands where SIGEL's does
  ControllerDef def = Sigel13();
  def.registers = 6;
  const Program p = ParsePrograms("LOAD -70001,70000\nADD 100000,-1\nJMP -40003\nJMP 40000\n", "big", def).at(0);
  EXPECT_EQ(p.code[0].a, static_cast<std::int16_t>(static_cast<std::uint32_t>(-70001) % 6));
  EXPECT_EQ(Decode(p, def).code[0].value, static_cast<std::int8_t>(70000 & 0xFF));
  EXPECT_EQ(p.code[1].a, 100000 % 6);
  EXPECT_EQ(p.code[1].b, -1);  // in range: kept as written, taken unsigned at decode
  for (std::size_t pc = 0; pc < 4; ++pc) {
    EXPECT_EQ(JumpTarget(pc, p.code[2].a, 4, Compat::kSigel13), JumpTarget(pc, -40003 % 4 - 4, 4, Compat::kSigel13));
    const long long sigel = (static_cast<long long>(pc) + 1 - 40003) % 4;
    EXPECT_EQ(JumpTarget(pc, p.code[2].a, 4, Compat::kSigel13), static_cast<std::size_t>(sigel < 0 ? -sigel : sigel));
    EXPECT_EQ(JumpTarget(pc, p.code[3].a, 4, Compat::kSigel13), (pc + 1 + 40000) % 4);
  }
  EXPECT_THROW(ParsePrograms("ADD 5000000000,1\n", "huge", def), ParseError);
  // without the profile the text stays strict
  EXPECT_THROW(ParsePrograms("LOAD 1,70000\n", "big", ControllerDef{}), ParseError);
}

// --- SIGEL's walker program ---------------------------------------------------------------------

TEST(Sigel13Profile, WalkerProgramSendsItsFirstMovesToSigelsDrives) {
  // on a model of SIGEL 1.3's interpreter built from its source, the best walker program's first
  // five MOVEs go to drives 16, 1, 10, 16, 10 (walker: 18 drives and sensors, MOVE 1 s, other
  // commands 1 ms; docs/sigel13.md#programs-and-the-sigel-13-profile)
  const std::filesystem::path file =
      std::filesystem::path(SIGEL_SOURCE_DIR) / ".." / "shared" / "sigel13" / "programs" / "walker_1.txt";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is absent (../shared)";
  ControllerDef def = Sigel13(WithMoveTime(1.0));
  const DecodedProgram decoded = Decode(LoadProgramFile(file.string(), def), def);
  Machine m;
  m.Reset(decoded);
  const std::vector<double> sensors(18, 0.5);
  std::vector<ActuatorCommand> commands(decoded.MaxCommandsPerRun(2 * kMs));
  std::vector<int> drives;
  while (drives.size() < 5 && m.now() < SecondsToTicks(60.0)) {
    const std::size_t n = m.Run(decoded, 2 * kMs, sensors, 18, commands);
    for (std::size_t i = 0; i < n; ++i) drives.push_back(commands[i].actuator);
  }
  drives.resize(5);
  EXPECT_EQ(drives, (std::vector<int>{16, 1, 10, 16, 10}));
}

}  // namespace
}  // namespace sigel::vm
