// What one episode gives back, as plain data: its result and why it ended. The evaluators carry
// it from the workers to the evolution, so this header keeps to the standard library (no
// MuJoCo, no machine): a caller of the evaluator interface sees no physics.
#pragma once

#include <cstdint>
#include <string_view>

namespace sigel::sim {

// why an episode ended
enum class EndReason { kDuration, kHeightBand, kFell, kNonFinite, kMujocoWarning, kMujocoError, kWallTime };
std::string_view EndReasonName(EndReason r);

struct EpisodeResult {
  double fitness = 0.0;
  double distance = 0.0;  // horizontal start-to-end distance of the torso, m
  EndReason end_reason = EndReason::kDuration;
  std::int64_t steps = 0;
  double simulated_seconds = 0.0;
};

}  // namespace sigel::sim
