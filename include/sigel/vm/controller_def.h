// Parameters of the controller machine (the [controller] table of an experiment), validated
// once at load. Simulated time is counted in integer ticks so that timing is exact.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "sigel/common/enum_table.h"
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
// the longest duration of one instruction: far beyond any sensible setting, and keeps sums in range
inline constexpr double kMaxDurationSeconds = 3600.0;

// whose semantics the machine follows where SIGEL 1.3 differs from sigel's own (docs/vm.md):
// X(enumerator, name as controller.compat spells it), in value order
#define SIGEL_COMPATS(X) \
  X(kNone, "none")       \
  X(kSigel13, "sigel-1.3")

enum class Compat : std::uint8_t { SIGEL_COMPATS(SIGEL_ENUMERATOR) };
inline constexpr auto kCompats = SIGEL_ENUM_TABLE(Compat, SIGEL_COMPATS);

constexpr std::string_view CompatName(Compat c) { return kCompats.Name(c); }
// nullopt if unknown
constexpr std::optional<Compat> ParseCompat(std::string_view name) { return kCompats.Parse(name); }

struct ControllerDef {
  int registers = 8;                // 1..32
  int register_bits = 8;            // 1..16, two's complement
  int max_delay_ms = 5000;          // cap of DELAY's wait, 0..3'600'000
  double instruction_time = 0.001;  // s, duration of every instruction but MOVE
  double move_time = 0.1;           // s, duration of MOVE (and how long a torque command lasts)
  // s, one instruction's own duration ([controller.durations], as SIGEL gives each command its
  // own); 0 = instruction_time, or move_time for MOVE
  std::array<double, kOpcodeCount> durations{};
  Language language = Language::AllInstructions();
  Compat compat = Compat::kNone;
};

// throws InputError whose key is the offending field ("register_bits": "= 17: must be in 1..16")
void Validate(const ControllerDef& def);

// duration of one execution of `op`, DELAY's wait not included
double InstructionSeconds(const ControllerDef& def, Opcode op);
Ticks InstructionTicks(const ControllerDef& def, Opcode op);

// under the sigel-1.3 profile an instruction the language does not allow is skipped at no time,
// as SIGEL skips it; otherwise a program holding one is refused
bool Skipped(const ControllerDef& def, Opcode op);

}  // namespace sigel::vm
