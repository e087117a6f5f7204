// A body's orientation as the pitch and roll channels and the gait analysis read it.
#pragma once

#include <array>

namespace sigel::sim {

// pitch and roll in degrees of a body's orientation quaternion w x y z (z up)
std::array<double, 2> PitchRoll(const double* quat);

}  // namespace sigel::sim
