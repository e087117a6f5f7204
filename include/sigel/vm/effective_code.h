// Effective-code analysis: which lines can influence a MOVE command, its value or its timing.
// The rest are introns: stripping them (DecodeKept with the effective mask) leaves every MOVE
// command and the time it is issued unchanged, because their durations are folded into the
// preceding kept line.
#pragma once

#include <cstddef>
#include <vector>

#include "sigel/common/hash.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program.h"

namespace sigel::vm {

// Strong (faint-variable) liveness over the looping control-flow graph, solved to a fixed point.
// MOVE, DELAY and every JMP that can change the flow are effective; SENSE, CMP and register ops
// are effective if what they write is read later by effective code; NOP never is. SENSE only
// may-writes R0 (it leaves R0 alone when there are no sensors), so it does not end R0's liveness.
struct EffectiveCode {
  std::vector<bool> effective;  // per program line
  std::size_t count = 0;        // number of effective lines
};

// under `def`'s profile (a line the sigel-1.3 profile skips is never effective); the first form
// with sigel's own semantics
EffectiveCode AnalyseEffectiveCode(const Program& program, int registers);
EffectiveCode AnalyseEffectiveCode(const Program& program, const ControllerDef& def);

// the program decoded with its introns stripped (under the sigel-1.3 profile: not stripped, see
// docs/vm.md); behaves exactly like Decode(program, def)
DecodedProgram DecodeEffective(const Program& program, const ControllerDef& def);

// what a program does under `def`, as a key: a 128-bit hash of its decoded effective code (every
// field the machine reads, with the introns' time folded in). Programs with equal keys issue the
// same commands at the same times on any sensor input. Throws InputError as Decode does.
Hash128 BehaviourKey(const Program& program, const ControllerDef& def);

}  // namespace sigel::vm
