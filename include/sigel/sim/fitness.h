// Fitness functions (docs/simulation.md#fitness-functions; SIGEL's own: docs/sigel13.md#sigels-fitness-functions),
// measured on the torso, z up. Formulas:
//   d = horizontal start-to-end distance of the torso, T = the nominal duration
//   nice_walking  d / T; 0 (and stop) once the torso height leaves start ± height_band
//   distance      d / T (SIGEL's "Simple"), no height rule
//   real_speed    horizontal path length, sampled every 0.5 s and at the end, / T
//   force         (d / T) / (1 + mean over steps of sum_i |m_i - mean m|), m_i = |force on joint i|
//                 in N·m or N; the nice_walking height rule applies
//   adaptive      100 · (d / T) · h / z0, h = sum over samples every 100 steps of min(z, z0)
//                 (z <= 0 counts 0) / (steps/100 + 2); stops once a sample has z < z0 / 2
// SIGEL measured 3-D distance; sigel measures on the ground plane, so sinking is no progress.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "sigel/common/enum_table.h"
#include "sigel/sim/episode_result.h"  // EndReason
#include "sigel/sim/mujoco_types.h"

namespace sigel::sim {

// X(enumerator, name as fitness.function spells it), in value order
#define SIGEL_FITNESS_FUNCTIONS(X) \
  X(kNiceWalking, "nice_walking")  \
  X(kDistance, "distance")         \
  X(kRealSpeed, "real_speed")      \
  X(kForce, "force")               \
  X(kAdaptive, "adaptive")

enum class FitnessFunction { SIGEL_FITNESS_FUNCTIONS(SIGEL_ENUMERATOR) };
inline constexpr auto kFitnessFunctions = SIGEL_ENUM_TABLE(FitnessFunction, SIGEL_FITNESS_FUNCTIONS);

constexpr std::string_view FitnessName(FitnessFunction f) { return kFitnessFunctions.Name(f); }
// throws InputError naming fitness.function and the valid names
FitnessFunction ParseFitnessName(std::string_view name);

struct FitnessDef {
  FitnessFunction function = FitnessFunction::kNiceWalking;
  double height_band = 0.5;  // m
};

// observes one episode step by step; plain data, reset per episode
class FitnessMeter {
 public:
  void Start(const FitnessDef& def, const mjModel& m, const mjData& d, int torso, std::int64_t nominal_steps);
  // after each mj_step; returns false when the fitness is decided and the episode may stop
  bool Observe(const mjModel& m, const mjData& d);
  EndReason stop_reason() const { return stop_reason_; }
  // the fitness for a nominal duration of T seconds; `valid` false (blow-up) gives 0
  double Finish(const mjData& d, double duration, bool valid) const;
  double Distance(const mjData& d) const;

 private:
  FitnessDef def_;
  int torso_ = 0;
  double x0_ = 0.0, y0_ = 0.0, z0_ = 0.0;
  std::int64_t step_ = 0;
  std::int64_t nominal_steps_ = 0;
  std::int64_t sample_every_ = 1;
  double last_x_ = 0.0, last_y_ = 0.0;
  double path_ = 0.0;
  double height_sum_ = 0.0;
  double unevenness_sum_ = 0.0;
  bool failed_ = false;
  EndReason stop_reason_ = EndReason::kDuration;
};

}  // namespace sigel::sim
