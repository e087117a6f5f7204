// Random programs from a language, with an explicit generator (common/rng.h), so the same seed
// gives the same program on every machine. Algorithm, one Rng draw sequence per call:
//   length  = Uniform(min_length, max_length)
//   per line: opcode = roulette over the language's weights (Below(total weight), first opcode
//             whose cumulative weight exceeds it, in Opcode order), then Arity(opcode) operands,
//             each Uniform(-31999, 31999); unused operands are 0 and draw nothing.
#pragma once

#include <cstddef>

#include "sigel/common/rng.h"
#include "sigel/vm/language.h"
#include "sigel/vm/program.h"

namespace sigel::vm {

// the language must allow at least one instruction
Opcode RandomOpcode(const Language& language, Rng& rng);
Instruction RandomInstruction(const Language& language, Rng& rng);

// requires min_length <= max_length
Program RandomProgram(const Language& language, std::size_t min_length, std::size_t max_length, Rng& rng);

}  // namespace sigel::vm
