// Parameters of the controller machine (the [controller] table of an experiment), validated
// once at load. Simulated time is counted in integer ticks so that timing is exact.
#pragma once

#include <cstdint>

#include "sigel/vm/language.h"
#include "sigel/vm/opcode.h"

namespace sigel::vm {

// --- time -------------------------------------------------------------------

// simulated time in nanoseconds
using Ticks = std::int64_t;
inline constexpr Ticks kTicksPerSecond = 1'000'000'000;
inline constexpr Ticks kTicksPerMillisecond = 1'000'000;

// seconds rounded to the nearest tick
Ticks SecondsToTicks(double seconds);
double TicksToSeconds(Ticks ticks);

// --- definition ---------------------------------------------------------------

inline constexpr int kMaxRegisters = 32;
inline constexpr int kMaxRegisterBits = 16;

struct ControllerDef {
  int registers = 8;                // 1..32
  int register_bits = 8;            // 1..16, two's complement
  int max_delay_ms = 5000;          // cap of DELAY's wait, 0..3'600'000
  double instruction_time = 0.001;  // s, duration of every instruction but MOVE
  double move_time = 0.1;           // s, duration of MOVE (and how long a torque command lasts)
  Language language = Language::AllInstructions();
};

// throws InputError naming the offending key ("controller.register_bits = 17: ...")
void Validate(const ControllerDef& def);

// duration of one execution of `op`, DELAY's wait not included
Ticks InstructionTicks(const ControllerDef& def, Opcode op);

}  // namespace sigel::vm
