#include "sigel/vm/machine.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "src/vm/wrap.h"

namespace sigel::vm {

namespace {

// index = value mod size for a positive size, the mathematical residue
std::uint32_t ModIndex(std::int32_t value, std::size_t size) {
  const auto n = static_cast<std::int64_t>(size);
  std::int64_t r = value % n;
  if (r < 0) r += n;
  return static_cast<std::uint32_t>(r);
}

}  // namespace

std::int32_t SensorToRegisterSigel13(double s, int register_bits) {
  s = s > 0.0 ? (s < 1.0 ? s : 1.0) : 0.0;
  const double span = static_cast<double>(std::int32_t{1} << register_bits);
  // C's conversion truncates toward 0; s = 1 gives 2^(w-1), which wraps to the minimum
  return Wrap(static_cast<std::int32_t>(s * span + static_cast<double>(RegisterMin(register_bits))), register_bits);
}

std::int32_t SensorToRegister(double s, int register_bits) {
  // written so that NaN fails both tests and reads as 0
  s = s > 0.0 ? (s < 1.0 ? s : 1.0) : 0.0;
  const auto steps = static_cast<double>((std::int32_t{1} << register_bits) - 1);
  return static_cast<std::int32_t>(std::floor(s * steps)) + RegisterMin(register_bits);
}

double RegisterToCommand(std::int32_t r0, int register_bits) {
  const std::int32_t full = std::max(RegisterMax(register_bits), std::int32_t{1});
  return std::clamp(static_cast<double>(r0) / static_cast<double>(full), -1.0, 1.0);
}

void Machine::Reset(const DecodedProgram& program) {
  registers_.fill(0);
  flag_ = false;
  pc_ = program.entry;
  now_ = 0;
  next_start_ = program.entry_delay;
  remainder_ = 0.0;
  executed_ = 0;
}

std::size_t Machine::Run(const DecodedProgram& program, Ticks budget, std::span<const double> sensors, int actuators,
                         std::span<ActuatorCommand> commands) {
  return program.compat == Compat::kSigel13 ? RunAs<Compat::kSigel13>(program, budget, sensors, actuators, commands)
                                            : RunAs<Compat::kNone>(program, budget, sensors, actuators, commands);
}

template <Compat kCompat>
std::size_t Machine::RunAs(const DecodedProgram& program, Ticks budget, std::span<const double> sensors, int actuators,
                           std::span<ActuatorCommand> commands) {
  constexpr bool kSigel = kCompat == Compat::kSigel13;
  assert(budget >= 0);
  const Ticks start = now_;
  const Ticks end = now_ + budget;
  now_ = end;
  const auto n = static_cast<std::uint32_t>(program.code.size());
  if (n == 0) return 0;
  assert(pc_ < n);

  const int bits = program.register_bits;
  // SIGEL selects drive and sensor (R + 2^(w-1)) mod n, so that the register's minimum is number 0
  const std::int32_t channel_offset = kSigel ? -RegisterMin(bits) : 0;
  const DecodedInstruction* code = program.code.data();
  std::int32_t* r = registers_.data();
  std::size_t written = 0;
  std::uint32_t pc = pc_;
  Ticks t = next_start_;
  std::uint64_t executed = 0;

  // SIGEL's time account, in seconds as SIGEL sums them (docs/vm.md#the-sigel-13-profile): a budget within the
  // last command's remainder runs nothing; else the remainder is paid, instructions run while
  // budget is left, and only an overdrawn budget sets the next remainder
  double left = kSigel ? TicksToSeconds(budget) : 0.0;
  const double full = left;
  if constexpr (kSigel) {
    if (left <= remainder_) {
      remainder_ -= left;
      next_start_ = end + SecondsToTicks(remainder_);
      return 0;
    }
    left -= remainder_;
  }

  while (kSigel ? left > 0.0 : t < end) {
    const DecodedInstruction& ins = code[pc];
    std::uint32_t next = pc + 1 == n ? 0 : pc + 1;
    Ticks duration = ins.duration;
    std::int32_t& ra = r[ins.a];
    const std::int32_t rb = r[ins.b];
    switch (ins.op) {
      case Opcode::kAdd:
        ra = Wrap(ra + rb, bits);
        break;
      case Opcode::kSub:
        ra = Wrap(ra - rb, bits);
        break;
      case Opcode::kMul:
        ra = Wrap(ra * rb, bits);
        break;
      case Opcode::kDiv:
        ra = rb == 0 ? 0 : Wrap(ra / rb, bits);
        break;
      case Opcode::kMod:
        if (rb == 0) {
          ra = 0;
        } else {
          const std::int32_t m = std::abs(rb);
          const std::int32_t residue = ra % m;
          // SIGEL adds m to every negative dividend's remainder, so a negative exact multiple gives m
          const bool shift = kSigel ? ra < 0 : residue < 0;
          ra = Wrap(shift ? residue + m : residue, bits);
        }
        break;
      case Opcode::kMax:
        ra = std::max(ra, rb);
        break;
      case Opcode::kMin:
        ra = std::min(ra, rb);
        break;
      case Opcode::kCopy:
        ra = rb;
        break;
      case Opcode::kLoad:
        ra = ins.value;
        break;
      case Opcode::kCmp:
        flag_ = ra <= rb;
        break;
      case Opcode::kJmp:
        if (flag_) {
          next = ins.target;
          duration = ins.taken_duration;
        }
        break;
      case Opcode::kDelay:
        if constexpr (kSigel) {
          left -= std::min(static_cast<double>(std::abs(ra)), program.max_delay_ms) * 0.001;
        } else {
          duration += std::min(static_cast<Ticks>(std::abs(ra)) * kTicksPerMillisecond, program.max_delay);
        }
        break;
      case Opcode::kNop:
        break;
      case Opcode::kSense:
        if (!sensors.empty()) {
          const double s = sensors[ModIndex(ra + channel_offset, sensors.size())];
          r[0] = kSigel ? SensorToRegisterSigel13(s, bits) : SensorToRegister(s, bits);
        }
        break;
      case Opcode::kMove:
        if (actuators > 0) {
          assert(written < commands.size() && "commands must hold MaxCommandsPerRun(budget)");
          if constexpr (kSigel) t = start + SecondsToTicks(full - left);  // when it started, in ticks
          commands[written++] = {
              static_cast<std::int32_t>(ModIndex(ra + channel_offset, static_cast<std::size_t>(actuators))),
              RegisterToCommand(r[0], bits), t};
        }
        break;
    }
    if constexpr (kSigel) {
      left -= ins.seconds;
    } else {
      t += duration;
    }
    pc = next;
    ++executed;
  }
  if constexpr (kSigel) {
    if (left < 0.0) remainder_ = -left;  // a budget used up exactly keeps the old remainder
    t = end + SecondsToTicks(remainder_);
  }
  pc_ = pc;
  next_start_ = t;
  executed_ += executed;
  return written;
}

template std::size_t Machine::RunAs<Compat::kNone>(const DecodedProgram&, Ticks, std::span<const double>, int,
                                                   std::span<ActuatorCommand>);
template std::size_t Machine::RunAs<Compat::kSigel13>(const DecodedProgram&, Ticks, std::span<const double>, int,
                                                      std::span<ActuatorCommand>);

}  // namespace sigel::vm
