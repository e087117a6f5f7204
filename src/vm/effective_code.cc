#include "sigel/vm/effective_code.h"

#include <cassert>
#include <cstdint>
#include <vector>

namespace sigel::vm {

namespace {

// registers in the low bits, the compare flag above them (kMaxRegisters <= 32)
using LiveSet = std::uint64_t;
constexpr LiveSet kFlag = LiveSet{1} << 32;
static_assert(kMaxRegisters <= 32);

LiveSet Reg(int operand, int registers) { return LiveSet{1} << RegisterIndex(operand, registers); }

// what one line reads, definitely writes and may write
struct Effects {
  LiveSet use = 0;
  LiveSet def = 0;      // overwritten on every path: ends liveness
  LiveSet may_def = 0;  // possibly overwritten: makes the line effective, keeps liveness
  bool always = false;  // an output (MOVE), time (DELAY) or control (JMP) effect
};

Effects EffectsOf(const Instruction& ins, std::size_t line, std::size_t length, int registers) {
  Effects e;
  const LiveSet ra = Reg(ins.a, registers);
  const LiveSet rb = Reg(ins.b, registers);
  switch (ins.op) {
    case Opcode::kAdd:
    case Opcode::kSub:
    case Opcode::kMul:
    case Opcode::kDiv:
    case Opcode::kMod:
    case Opcode::kMax:
    case Opcode::kMin:
      e.use = ra | rb;
      e.def = ra;
      break;
    case Opcode::kCopy:
      e.use = rb;
      e.def = ra;
      break;
    case Opcode::kLoad:
      e.def = ra;
      break;
    case Opcode::kCmp:
      e.use = ra | rb;
      e.def = kFlag;
      break;
    case Opcode::kJmp:
      // a jump to the next line changes nothing, taken or not
      if (JumpTarget(line, ins.a, length) != (line + 1) % length) {
        e.use = kFlag;
        e.always = true;
      }
      break;
    case Opcode::kDelay:
      e.use = ra;
      e.always = true;
      break;
    case Opcode::kNop:
      break;
    case Opcode::kSense:
      e.use = ra;
      e.may_def = Reg(0, registers);
      break;
    case Opcode::kMove:
      e.use = ra | Reg(0, registers);
      e.always = true;
      break;
  }
  return e;
}

}  // namespace

EffectiveCode AnalyseEffectiveCode(const Program& program, int registers) {
  const std::size_t n = program.size();
  EffectiveCode result;
  result.effective.assign(n, false);
  if (n == 0) return result;

  std::vector<Effects> effects(n);
  std::vector<std::size_t> jump_to(n);
  for (std::size_t i = 0; i < n; ++i) {
    effects[i] = EffectsOf(program.code[i], i, n, registers);
    jump_to[i] = program.code[i].op == Opcode::kJmp ? JumpTarget(i, program.code[i].a, n) : (i + 1) % n;
  }

  // live_in grows monotonically from empty, so the backward sweeps reach the least fixed point
  std::vector<LiveSet> live_in(n, 0);
  auto live_out = [&](std::size_t i) { return live_in[(i + 1) % n] | live_in[jump_to[i]]; };
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = n; i-- > 0;) {
      const Effects& e = effects[i];
      const LiveSet out = live_out(i);
      const bool effective = e.always || ((e.def | e.may_def) & out) != 0;
      const LiveSet in = (out & ~e.def) | (effective ? e.use : 0);
      if (in != live_in[i]) {
        assert((in & live_in[i]) == live_in[i]);
        live_in[i] = in;
        changed = true;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Effects& e = effects[i];
    if (e.always || ((e.def | e.may_def) & live_out(i)) != 0) {
      result.effective[i] = true;
      ++result.count;
    }
  }
  return result;
}

DecodedProgram DecodeEffective(const Program& program, const ControllerDef& def) {
  return DecodeKept(program, def, AnalyseEffectiveCode(program, def.registers).effective);
}

}  // namespace sigel::vm
