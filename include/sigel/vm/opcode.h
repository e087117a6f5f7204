// The fifteen instructions of the controller machine (DESIGN.md §2) and their static properties.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace sigel::vm {

// --- opcodes ----------------------------------------------------------------

// the order is the paper's and fixes the binary encoding: never reorder, only append
enum class Opcode : std::uint8_t {
  kAdd,
  kSub,
  kMul,
  kDiv,
  kMod,
  kCopy,
  kLoad,
  kCmp,
  kJmp,
  kDelay,
  kNop,
  kSense,
  kMove,
  kMax,
  kMin,
};

inline constexpr int kOpcodeCount = 15;

inline constexpr std::array<Opcode, kOpcodeCount> kAllOpcodes = {
    Opcode::kAdd,  Opcode::kSub,   Opcode::kMul,  Opcode::kDiv, Opcode::kMod,
    Opcode::kCopy, Opcode::kLoad,  Opcode::kCmp,  Opcode::kJmp, Opcode::kDelay,
    Opcode::kNop,  Opcode::kSense, Opcode::kMove, Opcode::kMax, Opcode::kMin,
};

constexpr int Index(Opcode op) { return static_cast<int>(op); }

// --- properties -------------------------------------------------------------

// upper-case mnemonic, e.g. "ADD"
std::string_view Mnemonic(Opcode op);

// case-insensitive lookup of a mnemonic; nullopt if it names no instruction
std::optional<Opcode> ParseMnemonic(std::string_view text);

// number of operands in the text form: 2 (register ops and LOAD), 1 (JMP DELAY SENSE MOVE), 0 (NOP)
int Arity(Opcode op);

}  // namespace sigel::vm
