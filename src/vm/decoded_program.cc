#include "sigel/vm/decoded_program.h"

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "src/vm/wrap.h"

namespace sigel::vm {

int RegisterIndex(int operand, int registers) {
  assert(registers > 0);
  const int r = operand % registers;
  return r < 0 ? r + registers : r;
}

int RegisterIndex(int operand, int registers, Compat compat) {
  if (compat == Compat::kNone) return RegisterIndex(operand, registers);
  assert(registers > 0);
  return static_cast<int>(static_cast<std::uint32_t>(operand) % static_cast<std::uint32_t>(registers));
}

std::size_t JumpTarget(std::size_t pc, int k, std::size_t length) { return JumpTarget(pc, k, length, Compat::kNone); }

std::size_t JumpTarget(std::size_t pc, int k, std::size_t length, Compat compat) {
  assert(length > 0);
  const auto n = static_cast<std::int64_t>(length);
  std::int64_t t = (static_cast<std::int64_t>(pc) + 1 + k) % n;
  // SIGEL 1.3 reflects a negative target (docs/vm.md#the-sigel-13-profile); sigel wraps it around
  if (t < 0) t = compat == Compat::kSigel13 ? -t : t + n;
  return static_cast<std::size_t>(t);
}

std::size_t DecodedProgram::MaxCommandsPerRun(Ticks budget) const {
  if (budget <= 0) return 0;
  // SIGEL's sums in seconds may round a budget up by a little: room for one MOVE more
  const std::size_t slack = compat == Compat::kSigel13 ? 1 : 0;
  return static_cast<std::size_t>((budget - 1) / move_duration) + 1 + slack;
}

namespace {

// the first kept line at or after each line (cyclically) and the time from that line to it
struct KeptFollower {
  std::uint32_t line = 0;
  Ticks ticks = 0;
};

std::vector<KeptFollower> KeptFollowers(const std::vector<bool>& keep, const std::vector<Ticks>& ticks) {
  const std::size_t n = keep.size();
  std::vector<KeptFollower> follower(n);
  // two backward passes around the cycle: the first finds a kept line for the wrap-around
  bool seen = false;
  KeptFollower next;
  for (std::size_t pass = 0; pass < 2; ++pass) {
    for (std::size_t j = n; j-- > 0;) {
      if (keep[j]) {
        next = {static_cast<std::uint32_t>(j), 0};
        seen = true;
      } else if (seen) {
        next.ticks += ticks[j];
      }
      follower[j] = next;
    }
  }
  return follower;
}

DecodedProgram DecodeImpl(const Program& program, const ControllerDef& def, const std::vector<bool>& keep) {
  assert(keep.size() == program.size());
  DecodedProgram out;
  out.registers = def.registers;
  out.register_bits = def.register_bits;
  out.max_delay = static_cast<Ticks>(def.max_delay_ms) * kTicksPerMillisecond;
  out.max_delay_ms = def.max_delay_ms;
  out.move_duration = InstructionTicks(def, Opcode::kMove);
  out.compat = def.compat;

  const std::size_t n = program.size();
  std::vector<Ticks> ticks(n);
  std::vector<std::uint32_t> decoded_index(n, 0);
  std::vector<bool> kept_line(keep);
  std::uint32_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Instruction& ins = program.code[i];
    if (Skipped(def, ins.op)) {
      // no time and no effect: dropped like an intron, with nothing to fold
      kept_line[i] = false;
      continue;
    }
    if (!def.language.Allows(ins.op)) {
      ErrorSite site;
      site.line = static_cast<int>(i + 1);  // the instruction's number: a front end finds its text line
      throw InputError(site, fmt::format("program line {}: {} is not allowed by the experiment's instructions", i + 1,
                                         Mnemonic(ins.op)));
    }
    ticks[i] = InstructionTicks(def, ins.op);
    if (kept_line[i]) decoded_index[i] = kept++;
  }
  if (kept == 0) return out;

  const std::vector<KeptFollower> follower = KeptFollowers(kept_line, ticks);
  out.entry = decoded_index[follower[0].line];
  out.entry_delay = follower[0].ticks;
  out.code.reserve(kept);
  out.source_line.reserve(kept);
  for (std::size_t i = 0; i < n; ++i) {
    if (!kept_line[i]) continue;
    const Instruction& ins = program.code[i];
    DecodedInstruction d;
    d.op = ins.op;
    d.a = static_cast<std::uint8_t>(RegisterIndex(ins.a, def.registers, def.compat));
    d.b = static_cast<std::uint8_t>(RegisterIndex(ins.b, def.registers, def.compat));
    d.duration = ticks[i] + follower[(i + 1) % n].ticks;
    d.seconds = InstructionSeconds(def, ins.op);
    if (Info(ins.op).operands == Operands::kRegisterImmediate) d.value = Wrap(ins.b, def.register_bits);
    if (Info(ins.op).operands == Operands::kOffset) {
      const KeptFollower& landing = follower[JumpTarget(i, ins.a, n, def.compat)];
      d.target = decoded_index[landing.line];
      d.taken_duration = ticks[i] + landing.ticks;
    }
    out.code.push_back(d);
    out.source_line.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

}  // namespace

DecodedProgram Decode(const Program& program, const ControllerDef& def) {
  return DecodeImpl(program, def, std::vector<bool>(program.size(), true));
}

DecodedProgram DecodeKept(const Program& program, const ControllerDef& def, const std::vector<bool>& keep) {
  return DecodeImpl(program, def, keep);
}

}  // namespace sigel::vm
