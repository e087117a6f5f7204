#include "sigel/vm/program_generator.h"

#include <cassert>
#include <cstdint>

namespace sigel::vm {

namespace {

std::int16_t RandomOperand(Rng& rng) {
  return static_cast<std::int16_t>(rng.Uniform(-kMaxGeneratedOperand, kMaxGeneratedOperand));
}

}  // namespace

Opcode RandomOpcode(const Language& language, Rng& rng) {
  const std::uint64_t total = language.TotalWeight();
  assert(total > 0);
  std::uint64_t pick = rng.Below(total);
  for (Opcode op : kAllOpcodes) {
    const std::uint64_t w = language.Weight(op);
    if (pick < w) return op;
    pick -= w;
  }
  assert(false && "roulette fell off the end");
  return Opcode::kNop;
}

Instruction RandomInstruction(const Language& language, Rng& rng) {
  Instruction ins;
  ins.op = RandomOpcode(language, rng);
  const int arity = Arity(ins.op);
  if (arity >= 1) ins.a = RandomOperand(rng);
  if (arity == 2) ins.b = RandomOperand(rng);
  return ins;
}

Program RandomProgram(const Language& language, std::size_t min_length, std::size_t max_length, Rng& rng) {
  assert(min_length <= max_length);
  const auto length = static_cast<std::size_t>(
      rng.Uniform(static_cast<std::int64_t>(min_length), static_cast<std::int64_t>(max_length)));
  Program program;
  program.code.reserve(length);
  for (std::size_t i = 0; i < length; ++i) program.code.push_back(RandomInstruction(language, rng));
  return program;
}

}  // namespace sigel::vm
