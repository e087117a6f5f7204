#include "sigel/sim/orientation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sigel::sim {

std::array<double, 2> PitchRoll(const double* q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  return {pitch * 180.0 / std::numbers::pi, roll * 180.0 / std::numbers::pi};
}

}  // namespace sigel::sim
