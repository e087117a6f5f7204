// The fifteen instructions of the controller machine (docs/vm.md#instructions), defined once in one table:
// mnemonic, operands, what each reads and writes, whether it acts beyond the registers, and its
// timing class. The enum, the text parser and printer, the binary form, the decoder, the
// effective-code analysis, the generator and the experiment file's instruction list all read it;
// adding an instruction is one row here plus its meaning in Machine::Run.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace sigel::vm {

// --- the table ----------------------------------------------------------------

// the operands of the text form `OP a,b` / `OP a` / `OP`
enum class Operands : std::uint8_t {
  kNone,               // NOP
  kRegister,           // one register designator
  kOffset,             // JMP's raw offset
  kRegisterRegister,   // destination, source
  kRegisterImmediate,  // destination, a value wrapped to the register width
};

// what an instruction reads or writes (bits)
enum Access : std::uint8_t { kNoAccess = 0, kRegA = 1, kRegB = 2, kRegR0 = 4, kCompareFlag = 8 };

// which duration of the experiment an instruction takes
enum class Timing : std::uint8_t { kInstruction, kMove };

// Rows in the binary encoding's order, which is the paper's: never reorder, only append.
// X(enumerator, mnemonic, operands, reads, writes, may_write, effect, timing, c)
//   may_write: possibly written (SENSE leaves R0 alone when there are no sensors)
//   effect: acts beyond the registers: a command (MOVE), time (DELAY) or control flow (JMP)
//   c: the instruction as a C99 statement for the exporter (export/c_controller.h): $a $b are
//      its registers, $v LOAD's immediate, $f the compare flag, $t the time, $jump a taken jump;
//      W, MODULO, MAXIMUM, MINIMUM, NOT_ABOVE, DELAY, SENSE and MOVE are the exported file's
//      helpers (functions, so that `MAX 3,3` is no self-comparison to a C compiler)
#define SIGEL_OPCODES(X)                                                                                            \
  X(kAdd, "ADD", kRegisterRegister, kRegA | kRegB, kRegA, 0, false, kInstruction, "$a = W($a + $b);")               \
  X(kSub, "SUB", kRegisterRegister, kRegA | kRegB, kRegA, 0, false, kInstruction, "$a = W($a - $b);")               \
  X(kMul, "MUL", kRegisterRegister, kRegA | kRegB, kRegA, 0, false, kInstruction, "$a = W($a * $b);")               \
  X(kDiv, "DIV", kRegisterRegister, kRegA | kRegB, kRegA, 0, false, kInstruction, "$a = $b == 0 ? 0 : W($a / $b);") \
  X(kMod, "MOD", kRegisterRegister, kRegA | kRegB, kRegA, 0, false, kInstruction, "$a = MODULO($a, $b);")           \
  X(kCopy, "COPY", kRegisterRegister, kRegB, kRegA, 0, false, kInstruction, "$a = $b;")                             \
  X(kLoad, "LOAD", kRegisterImmediate, 0, kRegA, 0, false, kInstruction, "$a = $v;")                                \
  X(kCmp, "CMP", kRegisterRegister, kRegA | kRegB, kCompareFlag, 0, false, kInstruction, "$f = NOT_ABOVE($a, $b);") \
  X(kJmp, "JMP", kOffset, kCompareFlag, 0, 0, true, kInstruction, "if ($f) $jump")                                  \
  X(kDelay, "DELAY", kRegister, kRegA, 0, 0, true, kInstruction, "$t += DELAY($a);")                                \
  X(kNop, "NOP", kNone, 0, 0, 0, false, kInstruction, "")                                                           \
  X(kSense, "SENSE", kRegister, kRegA, 0, kRegR0, false, kInstruction, "SENSE($a);")                                \
  X(kMove, "MOVE", kRegister, kRegA | kRegR0, 0, 0, true, kMove, "MOVE($a);")                                       \
  X(kMax, "MAX", kRegisterRegister, kRegA | kRegB, kRegA, 0, false, kInstruction, "$a = MAXIMUM($a, $b);")          \
  X(kMin, "MIN", kRegisterRegister, kRegA | kRegB, kRegA, 0, false, kInstruction, "$a = MINIMUM($a, $b);")

enum class Opcode : std::uint8_t {
#define SIGEL_OPCODE_ENUMERATOR(name, ...) name,
  SIGEL_OPCODES(SIGEL_OPCODE_ENUMERATOR)
#undef SIGEL_OPCODE_ENUMERATOR
};

struct OpcodeInfo {
  std::string_view mnemonic;
  Operands operands;
  std::uint8_t reads;
  std::uint8_t writes;
  std::uint8_t may_write;
  bool effect;
  Timing timing;
  std::string_view c;
};

inline constexpr std::array kOpcodeTable = {
#define SIGEL_OPCODE_INFO(name, mnemonic, operands, reads, writes, may_write, effect, timing, c) \
  OpcodeInfo{mnemonic,                                                                           \
             Operands::operands,                                                                 \
             static_cast<std::uint8_t>(reads),                                                   \
             static_cast<std::uint8_t>(writes),                                                  \
             static_cast<std::uint8_t>(may_write),                                               \
             effect,                                                                             \
             Timing::timing,                                                                     \
             c},
    SIGEL_OPCODES(SIGEL_OPCODE_INFO)
#undef SIGEL_OPCODE_INFO
};

inline constexpr int kOpcodeCount = static_cast<int>(kOpcodeTable.size());

inline constexpr std::array kAllOpcodes = {
#define SIGEL_OPCODE_VALUE(name, ...) Opcode::name,
    SIGEL_OPCODES(SIGEL_OPCODE_VALUE)
#undef SIGEL_OPCODE_VALUE
};

constexpr int Index(Opcode op) { return static_cast<int>(op); }
constexpr const OpcodeInfo& Info(Opcode op) { return kOpcodeTable[static_cast<std::size_t>(Index(op))]; }

// --- properties -------------------------------------------------------------

// upper-case mnemonic, e.g. "ADD"
constexpr std::string_view Mnemonic(Opcode op) { return Info(op).mnemonic; }

// case-insensitive lookup of a mnemonic; nullopt if it names no instruction
std::optional<Opcode> ParseMnemonic(std::string_view text);

// every mnemonic in table order, separated by spaces: "ADD SUB ... MIN"
std::string MnemonicList();

// number of operands in the text form: 2 (register ops and LOAD), 1 (JMP DELAY SENSE MOVE), 0 (NOP)
constexpr int Arity(Opcode op) {
  switch (Info(op).operands) {
    case Operands::kNone:
      return 0;
    case Operands::kRegister:
    case Operands::kOffset:
      return 1;
    case Operands::kRegisterRegister:
    case Operands::kRegisterImmediate:
      return 2;
  }
  return 0;
}

// whether the machine reads register operand a (b) of `op` as a register
constexpr bool UsesRegisterA(Opcode op) {
  const Operands o = Info(op).operands;
  return o == Operands::kRegister || o == Operands::kRegisterRegister || o == Operands::kRegisterImmediate;
}
constexpr bool UsesRegisterB(Opcode op) { return Info(op).operands == Operands::kRegisterRegister; }

}  // namespace sigel::vm
