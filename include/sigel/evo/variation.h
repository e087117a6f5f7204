// The genetic operators (docs/evolution.md#population-and-operators). Each takes its randomness from the
// tournament's own stream, so a child depends only on its parents and that stream.
#pragma once

#include <utility>

#include "sigel/common/rng.h"
#include "sigel/vm/language.h"
#include "sigel/vm/program.h"

namespace sigel::evo {

struct LengthLimits {
  std::size_t min = 1;
  std::size_t max = 1000;
};

// cut to `max` lines, or pad with random instructions of the language up to `min`
void RepairLength(vm::Program& program, const LengthLimits& limits, const vm::Language& language, Rng& rng);

// one-point crossover: cut points c1, c2 (in [1, len - 1], or 0 for a one-line parent), children
// a[0, c1) + b[c2, end) and b[0, c2) + a[c1, end), then length repair
std::pair<vm::Program, vm::Program> OnePointCrossover(const vm::Program& a, const vm::Program& b,
                                                      const LengthLimits& limits, const vm::Language& language,
                                                      Rng& rng);

// SIGEL's two-point segment swap: at c1, c2 segments of 1 + Below(len/10 + 1) lines (cut to fit)
// change places; then length repair
std::pair<vm::Program, vm::Program> SegmentSwap(const vm::Program& a, const vm::Program& b, const LengthLimits& limits,
                                                const vm::Language& language, Rng& rng);

// one of four kinds, equally likely: delete a line (insert if at the minimum), insert a random
// line (delete if at the maximum), replace a line by a random one, or modify a line (its opcode,
// drawn by the weights, or one operand, redrawn in ±31999; 50/50)
vm::Program Mutate(const vm::Program& parent, const LengthLimits& limits, const vm::Language& language, Rng& rng);

}  // namespace sigel::evo
