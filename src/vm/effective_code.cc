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

LiveSet Reg(int operand, const ControllerDef& def) {
  return LiveSet{1} << RegisterIndex(operand, def.registers, def.compat);
}

// what one line reads, definitely writes and may write
struct Effects {
  LiveSet use = 0;
  LiveSet def = 0;      // overwritten on every path: ends liveness
  LiveSet may_def = 0;  // possibly overwritten: makes the line effective, keeps liveness
  bool always = false;  // an output (MOVE), time (DELAY) or control (JMP) effect
};

// what an instruction reads and writes, from the opcode table
Effects EffectsOf(const Instruction& ins, std::size_t line, std::size_t length, const ControllerDef& def) {
  // a line the profile skips does nothing
  if (Skipped(def, ins.op)) return Effects{};
  const OpcodeInfo& info = Info(ins.op);
  auto set = [&](std::uint8_t access) {
    LiveSet out = 0;
    if ((access & kRegA) != 0) out |= Reg(ins.a, def);
    if ((access & kRegB) != 0) out |= Reg(ins.b, def);
    if ((access & kRegR0) != 0) out |= Reg(0, def);
    if ((access & kCompareFlag) != 0) out |= kFlag;
    return out;
  };
  Effects e;
  e.use = set(info.reads);
  e.def = set(info.writes);
  e.may_def = set(info.may_write);
  e.always = info.effect;
  // a jump to the next line changes nothing, taken or not
  if (info.operands == Operands::kOffset && JumpTarget(line, ins.a, length, def.compat) == (line + 1) % length) {
    e = Effects{};
  }
  return e;
}

}  // namespace

EffectiveCode AnalyseEffectiveCode(const Program& program, int registers) {
  ControllerDef def;
  def.registers = registers;
  return AnalyseEffectiveCode(program, def);
}

EffectiveCode AnalyseEffectiveCode(const Program& program, const ControllerDef& def) {
  const std::size_t n = program.size();
  EffectiveCode result;
  result.effective.assign(n, false);
  if (n == 0) return result;

  std::vector<Effects> effects(n);
  std::vector<std::size_t> jump_to(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Instruction& ins = program.code[i];
    effects[i] = EffectsOf(ins, i, n, def);
    const bool jumps = ins.op == Opcode::kJmp && !Skipped(def, ins.op);
    jump_to[i] = jumps ? JumpTarget(i, ins.a, n, def.compat) : (i + 1) % n;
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
  // SIGEL's remainder rule looks at where each instruction ends: folding an intron's time into
  // its predecessor would move those ends, so under the profile nothing is stripped
  if (def.compat == Compat::kSigel13) return Decode(program, def);
  return DecodeKept(program, def, AnalyseEffectiveCode(program, def).effective);
}

Hash128 BehaviourKey(const Program& program, const ControllerDef& def) {
  const DecodedProgram d = DecodeEffective(program, def);
  std::vector<std::uint8_t> bytes;
  bytes.reserve(32 * d.code.size() + 48);
  auto put = [&bytes](std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  };
  // the settings first, so that keys of different controllers never meet
  put(static_cast<std::uint64_t>(d.registers), 1);
  put(static_cast<std::uint64_t>(d.register_bits), 1);
  put(static_cast<std::uint64_t>(d.compat), 1);
  put(static_cast<std::uint64_t>(d.max_delay), 8);
  put(static_cast<std::uint64_t>(d.move_duration), 8);
  put(d.entry, 4);
  put(static_cast<std::uint64_t>(d.entry_delay), 8);
  for (const DecodedInstruction& ins : d.code) {
    // only the fields the machine reads for this opcode, so that unused operands do not split keys
    const bool load = Info(ins.op).operands == Operands::kRegisterImmediate;
    const bool jump = Info(ins.op).operands == Operands::kOffset;
    put(static_cast<std::uint64_t>(ins.op), 1);
    put(UsesRegisterA(ins.op) ? ins.a : 0, 1);
    put(UsesRegisterB(ins.op) ? ins.b : 0, 1);
    put(load ? static_cast<std::uint32_t>(ins.value) : 0, 4);
    put(jump ? ins.target : 0, 4);
    put(static_cast<std::uint64_t>(ins.duration), 8);
    put(jump ? static_cast<std::uint64_t>(ins.taken_duration) : 0, 8);
  }
  return Hash128Of(bytes);
}

}  // namespace sigel::vm
