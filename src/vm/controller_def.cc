#include "sigel/vm/controller_def.h"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel::vm {

namespace {

// one simulated hour per instruction is far beyond any sensible setting, and keeps sums in range
constexpr double kMaxDurationSeconds = 3600.0;

void RequireDuration(const char* key, double seconds) {
  if (!std::isfinite(seconds) || seconds <= 0.0 || seconds > kMaxDurationSeconds) {
    throw InputError(
        fmt::format("controller.{} = {}: must be a duration in seconds in (0, {}]", key, seconds, kMaxDurationSeconds));
  }
  if (SecondsToTicks(seconds) < 1) {
    throw InputError(
        fmt::format("controller.{} = {}: shorter than the 1 ns resolution of simulated time", key, seconds));
  }
}

}  // namespace

Ticks SecondsToTicks(double seconds) {
  return static_cast<Ticks>(std::llround(seconds * static_cast<double>(kTicksPerSecond)));
}

double TicksToSeconds(Ticks ticks) { return static_cast<double>(ticks) / static_cast<double>(kTicksPerSecond); }

void Validate(const ControllerDef& def) {
  if (def.registers < 1 || def.registers > kMaxRegisters) {
    throw InputError(fmt::format("controller.registers = {}: must be in 1..{}", def.registers, kMaxRegisters));
  }
  if (def.register_bits < 1 || def.register_bits > kMaxRegisterBits) {
    throw InputError(
        fmt::format("controller.register_bits = {}: must be in 1..{}", def.register_bits, kMaxRegisterBits));
  }
  if (def.max_delay_ms < 0 || def.max_delay_ms > 3'600'000) {
    throw InputError(fmt::format("controller.max_delay_ms = {}: must be in 0..3600000", def.max_delay_ms));
  }
  RequireDuration("instruction_time", def.instruction_time);
  RequireDuration("move_time", def.move_time);
  if (def.language.TotalWeight() == 0) {
    throw InputError("controller.instructions: no instruction has a weight above 0, so no program can be built");
  }
}

Ticks InstructionTicks(const ControllerDef& def, Opcode op) {
  return SecondsToTicks(Info(op).timing == Timing::kMove ? def.move_time : def.instruction_time);
}

}  // namespace sigel::vm
