// The genome: a flat array of small plain-data instructions. Interpretation lives elsewhere
// (decoded_program.h, machine.h).
#pragma once

#include <cstdint>
#include <vector>

#include "sigel/vm/opcode.h"

namespace sigel::vm {

// --- instruction ------------------------------------------------------------

// `OP a,b`: a and b are register designators (reg = operand mod registers), except LOAD's b
// (an immediate) and JMP's a (a raw offset). Unused operands are 0.
struct Instruction {
  Opcode op = Opcode::kNop;
  std::int16_t a = 0;
  std::int16_t b = 0;

  bool operator==(const Instruction&) const = default;
};

// operands are generated in ±31999 and stored in 16 bits (registers are at most 16 bits wide)
inline constexpr std::int16_t kMaxGeneratedOperand = 31999;

// --- program ----------------------------------------------------------------

// a linear program; it loops forever when run
struct Program {
  std::vector<Instruction> code;

  std::size_t size() const { return code.size(); }
  bool empty() const { return code.empty(); }
  bool operator==(const Program&) const = default;
};

}  // namespace sigel::vm
