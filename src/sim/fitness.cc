#include "sigel/sim/fitness.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "src/model/model_preparation.h"

namespace sigel::sim {

namespace {

// magnitude of the generalized force joint j carries: actuator, passive and constraint
double JointLoad(const mjModel& m, const mjData& d, int j) {
  const int dof = m.jnt_dofadr[j];
  return std::abs(d.qfrc_actuator[dof] + d.qfrc_passive[dof] + d.qfrc_constraint[dof]);
}

}  // namespace

FitnessFunction ParseFitnessName(std::string_view name) {
  if (const auto f = kFitnessFunctions.Parse(name)) return *f;
  throw InputError(fmt::format("fitness.function = \"{}\": unknown; one of {}", name, kFitnessFunctions.Join(", ")));
}

void FitnessMeter::Start(const FitnessDef& def, const mjModel& m, const mjData& d, int torso,
                         std::int64_t nominal_steps) {
  *this = FitnessMeter{};
  def_ = def;
  torso_ = torso;
  x0_ = last_x_ = d.xpos[3 * torso];
  y0_ = last_y_ = d.xpos[3 * torso + 1];
  z0_ = d.xpos[3 * torso + 2];
  nominal_steps_ = nominal_steps;
  // real_speed samples every 0.5 s, adaptive every 100 steps
  sample_every_ =
      def.function == FitnessFunction::kAdaptive ? 100 : std::max<std::int64_t>(1, std::llround(0.5 / m.opt.timestep));
}

bool FitnessMeter::Observe(const mjModel& m, const mjData& d) {
  ++step_;
  const double x = d.xpos[3 * torso_];
  const double y = d.xpos[3 * torso_ + 1];
  const double z = d.xpos[3 * torso_ + 2];
  const bool banded = def_.function == FitnessFunction::kNiceWalking || def_.function == FitnessFunction::kForce;
  if (banded && std::abs(z - z0_) > def_.height_band) {
    failed_ = true;
    stop_reason_ = EndReason::kHeightBand;
    return false;
  }
  if (def_.function == FitnessFunction::kForce) {
    // how unevenly the joints carry the load this step
    double sum = 0.0;
    int n = 0;
    for (int j = 0; j < m.njnt; ++j) {
      if (!model::IsHingeOrSlide(m, j)) continue;
      sum += JointLoad(m, d, j);
      ++n;
    }
    if (n > 0) {
      const double mean = sum / n;
      for (int j = 0; j < m.njnt; ++j) {
        if (model::IsHingeOrSlide(m, j)) unevenness_sum_ += std::abs(JointLoad(m, d, j) - mean);
      }
    }
  }
  if (step_ % sample_every_ == 0) {
    if (def_.function == FitnessFunction::kRealSpeed) {
      path_ += std::hypot(x - last_x_, y - last_y_);
      last_x_ = x;
      last_y_ = y;
    }
    if (def_.function == FitnessFunction::kAdaptive) {
      if (z > 0.0) height_sum_ += std::min(z, z0_);
      if (z < 0.5 * z0_) {
        stop_reason_ = EndReason::kFell;
        return false;
      }
    }
  }
  return true;
}

double FitnessMeter::Distance(const mjData& d) const {
  return std::hypot(d.xpos[3 * torso_] - x0_, d.xpos[3 * torso_ + 1] - y0_);
}

double FitnessMeter::Finish(const mjData& d, double duration, bool valid) const {
  if (!valid || failed_ || !(duration > 0.0)) return 0.0;
  const double speed = Distance(d) / duration;
  double f = 0.0;
  switch (def_.function) {
    case FitnessFunction::kNiceWalking:
    case FitnessFunction::kDistance:
      f = speed;
      break;
    case FitnessFunction::kRealSpeed:
      f = (path_ + std::hypot(d.xpos[3 * torso_] - last_x_, d.xpos[3 * torso_ + 1] - last_y_)) / duration;
      break;
    case FitnessFunction::kForce:
      f = speed / (1.0 + (step_ > 0 ? unevenness_sum_ / static_cast<double>(step_) : 0.0));
      break;
    case FitnessFunction::kAdaptive: {
      // SIGEL's nominal sample count, an integer division on purpose
      const auto samples = static_cast<double>(nominal_steps_ / 100 + 2);  // NOLINT(bugprone-integer-division)
      f = z0_ > 0.0 ? 100.0 * speed * (height_sum_ / samples) / z0_ : 0.0;
      break;
    }
  }
  return std::isfinite(f) ? f : 0.0;
}

}  // namespace sigel::sim
