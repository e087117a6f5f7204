#include "sigel/vm/controller_def.h"

#include <cmath>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel::vm {

namespace {

[[noreturn]] void Fail(std::string_view key, const std::string& message) {
  throw InputError(ErrorSite::Key(std::string(key)), message);
}

void RequireDuration(std::string_view key, double seconds) {
  if (!std::isfinite(seconds) || seconds <= 0.0 || seconds > kMaxDurationSeconds) {
    Fail(key, fmt::format("= {}: must be a duration in seconds in (0, {}]", seconds, kMaxDurationSeconds));
  }
  if (SecondsToTicks(seconds) < 1) {
    Fail(key, fmt::format("= {}: shorter than the 1 ns resolution of simulated time", seconds));
  }
}

}  // namespace

Ticks SecondsToTicks(double seconds) {
  return static_cast<Ticks>(std::llround(seconds * static_cast<double>(kTicksPerSecond)));
}

double TicksToSeconds(Ticks ticks) { return static_cast<double>(ticks) / static_cast<double>(kTicksPerSecond); }

void Validate(const ControllerDef& def) {
  if (def.registers < 1 || def.registers > kMaxRegisters) {
    Fail("registers", fmt::format("= {}: must be in 1..{}", def.registers, kMaxRegisters));
  }
  if (def.register_bits < 1 || def.register_bits > kMaxRegisterBits) {
    Fail("register_bits", fmt::format("= {}: must be in 1..{}", def.register_bits, kMaxRegisterBits));
  }
  if (def.max_delay_ms < 0 || def.max_delay_ms > 3'600'000) {
    Fail("max_delay_ms", fmt::format("= {}: must be in 0..3600000", def.max_delay_ms));
  }
  RequireDuration("instruction_time", def.instruction_time);
  RequireDuration("move_time", def.move_time);
  for (Opcode op : kAllOpcodes) {
    const double d = def.durations[static_cast<std::size_t>(Index(op))];
    if (d != 0.0) RequireDuration(fmt::format("durations.{}", Mnemonic(op)), d);
  }
  if (def.language.TotalWeight() == 0) {
    Fail("instructions", "no instruction has a weight above 0, so no program can be built");
  }
}

double InstructionSeconds(const ControllerDef& def, Opcode op) {
  const double own = def.durations[static_cast<std::size_t>(Index(op))];
  if (own != 0.0) return own;
  return Info(op).timing == Timing::kMove ? def.move_time : def.instruction_time;
}

Ticks InstructionTicks(const ControllerDef& def, Opcode op) { return SecondsToTicks(InstructionSeconds(def, op)); }

bool Skipped(const ControllerDef& def, Opcode op) { return def.compat == Compat::kSigel13 && !def.language.Allows(op); }

}  // namespace sigel::vm
