#include "sigel/render/frame_renderer.h"

#include <mujoco/mujoco.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/render/camera_path.h"
#include "sigel/render/offscreen_context.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/trajectory.h"
#include "tests/render/render_test_util.h"

namespace sigel::render {
namespace {

using testing::GreyVariance;
using testing::MeanDifference;
using testing::RenderTest;
using testing::TorsoBluePixels;

constexpr int kWidth = 160;
constexpr int kHeight = 120;

// the oscillator's gait on the quadruped, 4 s at 10 frames per second, and a renderer for it
class FrameRendererTest : public RenderTest {
 protected:
  const sim::Robot robot_ = testing::LoadBuiltin("quadruped");
  sim::Trajectory walk_{robot_, 10.0, false};

  void SetUp() override {
    RenderTest::SetUp();
    sim::Episode episode(robot_);
    sim::SimulationDef sim;
    sim.duration = 4.0;
    const sim::EpisodeResult r = episode.Run(robot_, testing::Oscillator(), sim, sim::FitnessDef{}, &walk_);
    ASSERT_GT(r.distance, 0.1);  // it walks
  }

  // frame f of the walk, tracked
  std::vector<std::uint8_t> Draw(FrameRenderer& renderer, std::size_t f, const std::string& labels = "") {
    const auto nq = static_cast<std::size_t>(robot_.model().nq);
    std::vector<double> torso;
    for (std::size_t g = 0; g < walk_.frames(); ++g) {
      renderer.SetPose(std::span(walk_.qpos()).subspan(g * nq, nq), {});
      double p[3];
      renderer.TorsoPosition(p);
      torso.insert(torso.end(), p, p + 3);
    }
    const CameraPath camera(CameraMode::kTrack, torso, walk_.frame_times(), 0.45, 0.18, renderer.fovy());
    renderer.SetPose(std::span(walk_.qpos()).subspan(f * nq, nq), {});
    renderer.Draw(camera.at(f), labels, labels.empty() ? "" : "1.00 s");
    return {renderer.pixels().begin(), renderer.pixels().end()};
  }
};

TEST_F(FrameRendererTest, DrawsTheQuadrupedOnItsFloor) {
  const OffscreenContext gl;
  FrameRenderer renderer(robot_, kWidth, kHeight);
  const std::vector<std::uint8_t> frame = Draw(renderer, 5);
  ASSERT_EQ(frame.size(), static_cast<std::size_t>(kWidth * kHeight * 3));
  // not blank: sky, checkered floor, shadow and robot
  EXPECT_GT(GreyVariance(frame), 300.0);
  // the blue torso in the middle of the picture
  EXPECT_GT(TorsoBluePixels(frame, kWidth, kHeight), 100);
  // the sky is at the top and the floor is at the bottom, lit: not black
  const std::uint8_t* bottom = frame.data() + 3 * (static_cast<std::size_t>(kHeight - 2) * kWidth + kWidth / 2);
  EXPECT_GT(bottom[0] + bottom[1] + bottom[2], 3 * 80);
}

TEST_F(FrameRendererTest, TwoFramesOfAWalkingGaitDifferAndOneFrameTwiceIsTheSame) {
  const OffscreenContext gl;
  FrameRenderer renderer(robot_, kWidth, kHeight);
  const std::vector<std::uint8_t> early = Draw(renderer, 5);
  const std::vector<std::uint8_t> late = Draw(renderer, 35);
  EXPECT_GT(MeanDifference(early, late), 1.0);
  EXPECT_EQ(Draw(renderer, 5), early);
}

TEST_F(FrameRendererTest, TheOverlayIsDrawnInTheTopLeftCorner) {
  const OffscreenContext gl;
  FrameRenderer renderer(robot_, kWidth, kHeight);
  const std::vector<std::uint8_t> plain = Draw(renderer, 5);
  const std::vector<std::uint8_t> labelled = Draw(renderer, 5, "time");
  auto corner = [](const std::vector<std::uint8_t>& rgb, int x0, int y0) {
    std::vector<std::uint8_t> out;
    for (int y = y0; y < y0 + 12; ++y) {
      const auto row = rgb.begin() + 3 * (y * kWidth + x0);
      out.insert(out.end(), row, row + 3 * 30);
    }
    return out;
  };
  EXPECT_GT(MeanDifference(corner(plain, 0, 0), corner(labelled, 0, 0)), 10.0);
  EXPECT_EQ(corner(plain, kWidth - 30, kHeight - 12), corner(labelled, kWidth - 30, kHeight - 12));
}

TEST_F(FrameRendererTest, DrawsFromItsOwnCopyOfTheModel) {
  const int offwidth = robot_.model().vis.global.offwidth;
  const OffscreenContext gl;
  FrameRenderer renderer(robot_, 2 * offwidth, 64);
  EXPECT_EQ(robot_.model().vis.global.offwidth, offwidth);
  renderer.SetPose(std::span(walk_.qpos()).first(static_cast<std::size_t>(robot_.model().nq)), {});
  // legs of 0.4 m around a 0.3 m torso
  EXPECT_GT(renderer.RobotRadius(), 0.3);
  EXPECT_LT(renderer.RobotRadius(), 0.6);
  // the feet stand on the floor, 0.18 m below the torso
  EXPECT_NEAR(renderer.RobotBottom(), 0.0, 0.05);
}

TEST_F(FrameRendererTest, RefusesAPictureSizeOutOfRange) {
  const OffscreenContext gl;
  for (const auto& [w, h] : {std::pair{8, 120}, std::pair{160, 0}, std::pair{kMaxPictureSide + 2, 120}}) {
    try {
      FrameRenderer renderer(robot_, w, h);
      ADD_FAILURE() << w << "x" << h << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fmt::format("--width {} --height {}", w, h)), std::string::npos) << e.what();
    }
  }
}

// a blue torso box in group 3, which MuJoCo hides, on grey legs; with `visual` the torso also
// has a small red sphere in group 0
sim::Robot CollisionTorso(bool visual) {
  const std::string xml = fmt::format(R"(<mujoco>
  <visual><headlight ambient="0.4 0.4 0.4" diffuse="0.8 0.8 0.8"/></visual>
  <worldbody>
    <geom type="plane" size="5 5 0.1" rgba="0.6 0.6 0.6 1"/>
    <body name="torso" pos="0 0 0.25">
      <freejoint/>
      <geom type="box" size="0.15 0.08 0.04" group="3" rgba="0.3 0.4 0.7 1"/>
      {}
      <body name="leg"><joint name="hip" type="hinge" axis="0 1 0" limited="true" range="-30 30"/>
        <geom type="capsule" fromto="0.1 0 0 0.1 0 -0.2" size="0.02" rgba="0.5 0.5 0.5 1"/></body>
      <body name="stiff_leg"><geom type="capsule" fromto="-0.1 0 0 -0.1 0 -0.2" size="0.02" rgba="0.5 0.5 0.5 1"/></body>
    </body>
  </worldbody>
  <actuator><motor joint="hip" ctrlrange="-1 1" ctrllimited="true"/></actuator>
</mujoco>)",
                                      visual ? R"(<geom type="sphere" size="0.02" rgba="1 0 0 1"/>)" : "");
  const std::string path = ::testing::TempDir() + (visual ? "visual_torso.xml" : "collision_torso.xml");
  std::ofstream(path) << xml;
  sim::RobotDef def;
  def.model = path;
  def.settle_time = 0.0;
  return sim::Robot::Load(def);
}

TEST_F(RenderTest, ABodyWithoutVisualGeomsIsDrawnByItsCollisionShapes) {
  const OffscreenContext gl;
  auto blue = [](const sim::Robot& robot) {
    FrameRenderer renderer(robot, kWidth, kHeight);
    renderer.SetPose(std::span(robot.model().qpos0, static_cast<std::size_t>(robot.model().nq)), {});
    CameraPose pose;
    renderer.TorsoPosition(pose.lookat);
    pose.distance = 0.8;
    renderer.Draw(pose, "", "");
    return TorsoBluePixels(renderer.pixels(), kWidth, kHeight);
  };
  const sim::Robot stand_in = CollisionTorso(false);
  EXPECT_GT(blue(stand_in), 200);
  EXPECT_EQ(stand_in.model().geom_group[1], 3);  // the shared model is left as it is
  // where the body has a visual geom, its collision box stays hidden, as in MuJoCo's viewer
  EXPECT_EQ(blue(CollisionTorso(true)), 0);
}

}  // namespace
}  // namespace sigel::render
