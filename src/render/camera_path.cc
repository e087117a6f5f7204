#include "sigel/render/camera_path.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel::render {

CameraMode ParseCameraMode(std::string_view name) {
  if (const auto mode = kCameraModes.Parse(name)) return *mode;
  throw InputError(fmt::format("--camera {}: unknown camera; use {}", name, kCameraModes.Join(", ", " or ")));
}

CameraPath::CameraPath(CameraMode mode, std::span<const double> torso, std::span<const double> times, double radius,
                       double height, double fovy) {
  const std::size_t n = times.size();
  if (n == 0) return;
  const double* start = torso.data();
  const double* end = torso.data() + 3 * (n - 1);

  // the robot fills about 95 % of the picture's height; the fixed camera leaves room to walk
  const double half_fov = 0.5 * std::clamp(fovy, 10.0, 120.0) * std::numbers::pi / 180.0;
  const double fit = std::max(radius, 0.05) / std::tan(half_fov) * 1.05;
  const double distance = mode == CameraMode::kTrack ? fit : 2.0 * fit;

  // side-on to the overall direction of travel, turned 20 degrees towards the front; MuJoCo's
  // default azimuth where the robot barely moved
  double azimuth = 90.0;
  const double dx = end[0] - start[0];
  const double dy = end[1] - start[1];
  if (std::hypot(dx, dy) > 0.25 * radius) azimuth = std::atan2(dy, dx) * 180.0 / std::numbers::pi + 110.0;

  // halfway between the torso and the robot's lowest point: legs and feet in the picture
  const double drop = 0.5 * std::clamp(height, 0.0, radius);
  poses_.resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    CameraPose& p = poses_[f];
    p.distance = distance;
    p.azimuth = azimuth;
    p.elevation = kElevation;
    if (mode == CameraMode::kFixed) {
      std::copy(start, start + 3, p.lookat);
      p.lookat[2] -= drop;
      continue;
    }
    // centred Gaussian average over +-3 sigma, renormalised at the ends of the episode
    double sum[3] = {0.0, 0.0, 0.0};
    double weight = 0.0;
    const double t = times[f];
    const double window = 3.0 * kSmoothingSeconds;
    const auto first =
        static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), t - window) - times.begin());
    for (std::size_t g = first; g < n && times[g] <= t + window; ++g) {
      const double u = (times[g] - t) / kSmoothingSeconds;
      const double w = std::exp(-0.5 * u * u);
      for (int k = 0; k < 3; ++k) sum[k] += w * torso[3 * g + static_cast<std::size_t>(k)];
      weight += w;
    }
    for (int k = 0; k < 3; ++k) p.lookat[k] = sum[k] / weight;
    p.lookat[2] -= drop;
  }
}

}  // namespace sigel::render
