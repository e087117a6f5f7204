#include "sigel/render/camera_path.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"

namespace sigel::render {
namespace {

// a torso walking along +x at 0.2 m/s and bobbing 2 cm at 2 Hz, sampled at 30 fps for 4 s
struct Walk {
  std::vector<double> times;
  std::vector<double> torso;
  Walk() {
    for (int f = 0; f <= 120; ++f) {
      const double t = f / 30.0;
      times.push_back(t);
      torso.insert(torso.end(), {0.2 * t, 0.0, 0.18 + 0.02 * std::sin(2.0 * 2.0 * std::numbers::pi * t)});
    }
  }
};

TEST(CameraPath, TrackFollowsTheTorsoSmoothly) {
  const Walk w;
  const CameraPath path(CameraMode::kTrack, w.torso, w.times, 0.4, 0.0, 45.0);
  ASSERT_EQ(path.frames(), w.times.size());
  for (std::size_t f = 0; f + 1 < path.frames(); ++f) {
    // on the torso's line, and the bobbing averaged away
    EXPECT_NEAR(path.at(f).lookat[1], 0.0, 1e-12);
    EXPECT_NEAR(path.at(f).lookat[2], 0.18, 0.005) << f;
    // no jumps: about the torso's own 0.2 m/s / 30 fps per frame
    EXPECT_LT(std::abs(path.at(f + 1).lookat[0] - path.at(f).lookat[0]), 0.012) << f;
  }
  // in the middle of the walk it looks straight at the torso (a centred average has no lag)
  EXPECT_NEAR(path.at(60).lookat[0], w.torso[3 * 60], 1e-3);
  EXPECT_GT(path.at(120).lookat[0], 0.7);
  // side-on to the walk along +x, a little from the front, looking down
  EXPECT_NEAR(path.at(0).azimuth, 110.0, 1e-9);
  EXPECT_LT(path.at(0).elevation, 0.0);
  // the robot (radius 0.4 m) fits a 45 degree field of view
  EXPECT_GT(path.at(0).distance * std::tan(22.5 * std::numbers::pi / 180.0), 0.4);
  EXPECT_LT(path.at(0).distance, 2.0);
}

TEST(CameraPath, FixedFramesTheStartFromFurtherAway) {
  const Walk w;
  const CameraPath fixed(CameraMode::kFixed, w.torso, w.times, 0.4, 0.0, 45.0);
  const CameraPath track(CameraMode::kTrack, w.torso, w.times, 0.4, 0.0, 45.0);
  for (std::size_t f = 0; f < fixed.frames(); ++f) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(fixed.at(f).lookat[k], w.torso[static_cast<std::size_t>(k)]) << f;
    EXPECT_EQ(fixed.at(f).distance, fixed.at(0).distance);
  }
  EXPECT_GT(fixed.at(0).distance, track.at(0).distance);
}

TEST(CameraPath, WalkingDirectionSetsTheAzimuthAndStandingStillKeepsTheDefault) {
  std::vector<double> times = {0.0, 1.0};
  const CameraPath along_y(CameraMode::kTrack, std::vector<double>{0, 0, 0.2, 0, 1, 0.2}, times, 0.4, 0.0, 45.0);
  EXPECT_NEAR(along_y.at(0).azimuth, 200.0, 1e-9);
  const CameraPath still(CameraMode::kTrack, std::vector<double>{0, 0, 0.2, 0.01, 0, 0.2}, times, 0.4, 0.0, 45.0);
  EXPECT_NEAR(still.at(0).azimuth, 90.0, 1e-9);
}

TEST(CameraPath, LooksHalfwayDownFromTheTorsoToTheFeet) {
  const Walk w;
  for (CameraMode mode : {CameraMode::kTrack, CameraMode::kFixed}) {
    const CameraPath level(mode, w.torso, w.times, 0.4, 0.0, 45.0);
    const CameraPath lowered(mode, w.torso, w.times, 0.4, 0.18, 45.0);
    EXPECT_NEAR(lowered.at(60).lookat[2], level.at(60).lookat[2] - 0.09, 1e-12);
    EXPECT_EQ(lowered.at(60).lookat[0], level.at(60).lookat[0]);
  }
}

TEST(CameraPath, ModesByName) {
  EXPECT_EQ(ParseCameraMode("track"), CameraMode::kTrack);
  EXPECT_EQ(ParseCameraMode("fixed"), CameraMode::kFixed);
  EXPECT_EQ(CameraModeName(CameraMode::kFixed), "fixed");
  try {
    ParseCameraMode("orbit");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--camera orbit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sigel::render
