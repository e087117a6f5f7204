#include "sigel/evo/variation.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "sigel/vm/program_generator.h"

namespace sigel::evo {

namespace {

using vm::Instruction;
using vm::Program;

std::ptrdiff_t Offset(std::size_t i) { return static_cast<std::ptrdiff_t>(i); }

std::size_t CutPoint(std::size_t length, Rng& rng) {
  if (length < 2) return 0;
  return static_cast<std::size_t>(rng.Uniform(1, static_cast<std::int64_t>(length) - 1));
}

// a[0, ca) + b[cb, cb + nb) + a[ca + na, end)
Program Splice(const Program& a, std::size_t ca, std::size_t na, const Program& b, std::size_t cb, std::size_t nb) {
  Program child;
  child.code.reserve(a.size() - na + nb);
  child.code.insert(child.code.end(), a.code.begin(), a.code.begin() + Offset(ca));
  child.code.insert(child.code.end(), b.code.begin() + Offset(cb), b.code.begin() + Offset(cb + nb));
  child.code.insert(child.code.end(), a.code.begin() + Offset(ca + na), a.code.end());
  return child;
}

std::int16_t RandomOperand(Rng& rng) {
  return static_cast<std::int16_t>(rng.Uniform(-vm::kMaxGeneratedOperand, vm::kMaxGeneratedOperand));
}

}  // namespace

void RepairLength(Program& program, const LengthLimits& limits, const vm::Language& language, Rng& rng) {
  if (program.size() > limits.max) program.code.resize(limits.max);
  while (program.size() < limits.min) program.code.push_back(vm::RandomInstruction(language, rng));
}

std::pair<Program, Program> OnePointCrossover(const Program& a, const Program& b, const LengthLimits& limits,
                                              const vm::Language& language, Rng& rng) {
  const std::size_t ca = CutPoint(a.size(), rng);
  const std::size_t cb = CutPoint(b.size(), rng);
  std::pair<Program, Program> children{Splice(a, ca, a.size() - ca, b, cb, b.size() - cb),
                                       Splice(b, cb, b.size() - cb, a, ca, a.size() - ca)};
  RepairLength(children.first, limits, language, rng);
  RepairLength(children.second, limits, language, rng);
  return children;
}

std::pair<Program, Program> SegmentSwap(const Program& a, const Program& b, const LengthLimits& limits,
                                        const vm::Language& language, Rng& rng) {
  const std::size_t ca = CutPoint(a.size(), rng);
  const std::size_t cb = CutPoint(b.size(), rng);
  auto segment = [&rng](std::size_t length, std::size_t cut) {
    const std::size_t wanted = 1 + rng.Below(length / 10 + 1);
    return std::min(wanted, length - cut);
  };
  const std::size_t na = segment(a.size(), ca);
  const std::size_t nb = segment(b.size(), cb);
  std::pair<Program, Program> children{Splice(a, ca, na, b, cb, nb), Splice(b, cb, nb, a, ca, na)};
  RepairLength(children.first, limits, language, rng);
  RepairLength(children.second, limits, language, rng);
  return children;
}

Program Mutate(const Program& parent, const LengthLimits& limits, const vm::Language& language, Rng& rng) {
  Program child = parent;
  RepairLength(child, limits, language, rng);
  const std::uint64_t kind = rng.Below(4);
  const bool can_delete = child.size() > limits.min && !child.empty();
  const bool can_insert = child.size() < limits.max;
  if (child.empty() || kind == 1 || (kind == 0 && !can_delete)) {
    if (can_insert) {
      const std::size_t at = rng.Below(child.size() + 1);
      child.code.insert(child.code.begin() + Offset(at), vm::RandomInstruction(language, rng));
    } else if (can_delete) {
      child.code.erase(child.code.begin() + Offset(rng.Below(child.size())));
    }
    return child;
  }
  const std::size_t at = rng.Below(child.size());
  if (kind == 0) {
    child.code.erase(child.code.begin() + Offset(at));
    return child;
  }
  if (kind == 2) {
    child.code[at] = vm::RandomInstruction(language, rng);
    return child;
  }
  Instruction& ins = child.code[at];
  if (rng.Below(2) == 0) {
    // a new opcode keeps the operands it can use, draws those it lacks, and drops the rest
    ins.op = vm::RandomOpcode(language, rng);
    const int arity = vm::Arity(ins.op);
    if (arity < 2) ins.b = 0;
    if (arity < 1) ins.a = 0;
    if (arity >= 1 && ins.a == 0) ins.a = RandomOperand(rng);
    if (arity == 2 && ins.b == 0) ins.b = RandomOperand(rng);
  } else {
    const int arity = vm::Arity(ins.op);
    if (arity == 2 && rng.Below(2) == 1) {
      ins.b = RandomOperand(rng);
    } else if (arity >= 1) {
      ins.a = RandomOperand(rng);
    }
  }
  return child;
}

}  // namespace sigel::evo
