// What one episode gives back, as plain data: its result and why it ended. The evaluators carry
// it from the workers to the evolution, so this header keeps to the standard library (no
// MuJoCo, no machine): a caller of the evaluator interface sees no physics.
#pragma once

#include <cstdint>
#include <string_view>

#include "sigel/common/enum_table.h"

namespace sigel::sim {

// why an episode ended: X(enumerator, name as results print and store it), in value order
#define SIGEL_END_REASONS(X)          \
  X(kDuration, "duration")            \
  X(kHeightBand, "height_band")       \
  X(kFell, "fell")                    \
  X(kNonFinite, "non_finite")         \
  X(kMujocoWarning, "mujoco_warning") \
  X(kMujocoError, "mujoco_error")     \
  X(kWallTime, "wall_time")

enum class EndReason { SIGEL_END_REASONS(SIGEL_ENUMERATOR) };
inline constexpr auto kEndReasons = SIGEL_ENUM_TABLE(EndReason, SIGEL_END_REASONS);

constexpr std::string_view EndReasonName(EndReason r) { return kEndReasons.Name(r); }

struct EpisodeResult {
  double fitness = 0.0;
  double distance = 0.0;  // horizontal start-to-end distance of the torso, m
  EndReason end_reason = EndReason::kDuration;
  std::int64_t steps = 0;
  double simulated_seconds = 0.0;
};

}  // namespace sigel::sim
