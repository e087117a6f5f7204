// A program decoded for one controller definition: register designators reduced, jump targets
// resolved, durations in ticks. Read-only while it runs; one is shared by every worker.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sigel/vm/controller_def.h"
#include "sigel/vm/program.h"

namespace sigel::vm {

// --- operand decoding -------------------------------------------------------

// register designator -> register index: the mathematical modulo, so -11782 mod 8 = 2; under
// the sigel-1.3 profile SIGEL's: the operand taken as a 32-bit unsigned number, mod registers
int RegisterIndex(int operand, int registers);
int RegisterIndex(int operand, int registers, Compat compat);

// where a taken `JMP k` at `pc` lands in a program of `length` lines: (pc + 1 + k) mod length;
// under the sigel-1.3 profile SIGEL's: the signed remainder, negated when negative
std::size_t JumpTarget(std::size_t pc, int k, std::size_t length);
std::size_t JumpTarget(std::size_t pc, int k, std::size_t length, Compat compat);

// --- decoded form -----------------------------------------------------------

// Fall-through always goes to the next decoded instruction (cyclically). `duration` is the time
// from this instruction's start to the next one's; a decoded program with introns stripped folds
// the introns' time into it, so every kept instruction starts exactly when it did before.
struct DecodedInstruction {
  Opcode op = Opcode::kNop;
  std::uint8_t a = 0;        // register index: destination, or the one operand
  std::uint8_t b = 0;        // register index: source
  std::int32_t value = 0;    // LOAD: the immediate, wrapped to the register width
  std::uint32_t target = 0;  // JMP: decoded index when taken
  Ticks duration = 0;        // DELAY's wait comes on top
  Ticks taken_duration = 0;  // JMP: duration when taken
  double seconds = 0.0;      // sigel-1.3 profile: its own duration in seconds, as SIGEL counts it
};

struct DecodedProgram {
  std::vector<DecodedInstruction> code;
  std::vector<std::uint32_t> source_line;  // 0-based program line of each decoded instruction
  std::uint32_t entry = 0;                 // first instruction run after a reset
  Ticks entry_delay = 0;                   // time before it (stripped leading introns)
  int registers = 8;
  int register_bits = 8;
  Ticks max_delay = 0;  // DELAY's cap
  double max_delay_ms = 0.0;
  Ticks move_duration = 0;
  Compat compat = Compat::kNone;

  // upper bound of the MOVE commands one call of Machine::Run with this budget can issue
  std::size_t MaxCommandsPerRun(Ticks budget) const;
};

// decodes every line; throws InputError naming the first line whose instruction the
// definition's language does not allow (under the sigel-1.3 profile such lines are skipped at no
// time: Skipped). `def` must be valid (Validate).
DecodedProgram Decode(const Program& program, const ControllerDef& def);

// decodes only the lines with keep[i] set, folding the others' time into their predecessors.
// The dropped lines must have fixed durations and never branch (introns: effective_code.h).
DecodedProgram DecodeKept(const Program& program, const ControllerDef& def, const std::vector<bool>& keep);

}  // namespace sigel::vm
