#include "sigel/vm/opcode.h"

#include <array>
#include <cctype>
#include <optional>
#include <string_view>

namespace sigel::vm {

namespace {

constexpr std::array<std::string_view, kOpcodeCount> kMnemonics = {
    "ADD", "SUB", "MUL", "DIV", "MOD", "COPY", "LOAD", "CMP", "JMP", "DELAY", "NOP", "SENSE", "MOVE", "MAX", "MIN",
};

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(a[i])) != static_cast<unsigned char>(b[i])) return false;
  }
  return true;
}

}  // namespace

std::string_view Mnemonic(Opcode op) { return kMnemonics[static_cast<std::size_t>(Index(op))]; }

std::optional<Opcode> ParseMnemonic(std::string_view text) {
  for (Opcode op : kAllOpcodes) {
    if (EqualsIgnoreCase(text, Mnemonic(op))) return op;
  }
  return std::nullopt;
}

int Arity(Opcode op) {
  switch (op) {
    case Opcode::kNop:
      return 0;
    case Opcode::kJmp:
    case Opcode::kDelay:
    case Opcode::kSense:
    case Opcode::kMove:
      return 1;
    default:
      return 2;
  }
}

}  // namespace sigel::vm
