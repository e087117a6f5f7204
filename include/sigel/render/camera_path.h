// Where the camera looks in each frame of a video. The episode is over before the first frame is
// drawn, so the camera can use the whole path: `track` follows a centred moving average of the
// torso (no lag, no jitter from the gait's bobbing) and `fixed` frames the start; both look at
// the walk side-on, from the direction the robot travelled overall, at the robot's middle
// height.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "sigel/common/enum_table.h"

namespace sigel::render {

// X(enumerator, name as --camera spells it), in value order
#define SIGEL_CAMERA_MODES(X) \
  X(kTrack, "track")          \
  X(kFixed, "fixed")

enum class CameraMode { SIGEL_CAMERA_MODES(SIGEL_ENUMERATOR) };
inline constexpr auto kCameraModes = SIGEL_ENUM_TABLE(CameraMode, SIGEL_CAMERA_MODES);

constexpr std::string_view CameraModeName(CameraMode mode) { return kCameraModes.Name(mode); }
// throws InputError naming --camera and the valid names
CameraMode ParseCameraMode(std::string_view name);

// MuJoCo's free camera (mjvCamera): a point looked at, a distance, angles in degrees
struct CameraPose {
  double lookat[3] = {0.0, 0.0, 0.0};
  double distance = 1.0;
  double azimuth = 90.0;
  double elevation = -20.0;
};

class CameraPath {
 public:
  // width of the track camera's moving average (a Gaussian's standard deviation), s
  static constexpr double kSmoothingSeconds = 0.4;
  static constexpr double kElevation = -20.0;

  // `torso` holds x y z per frame at `times`; `radius` bounds the robot around its torso and
  // `height` is how far the robot reaches below its torso at the start, m (the camera looks at
  // the middle of that); `fovy` is the camera's vertical field of view, degrees
  CameraPath(CameraMode mode, std::span<const double> torso, std::span<const double> times, double radius,
             double height, double fovy);

  std::size_t frames() const { return poses_.size(); }
  const CameraPose& at(std::size_t frame) const { return poses_[frame]; }

 private:
  std::vector<CameraPose> poses_;
};

}  // namespace sigel::render
