#include "sigel/sim/gait.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "sigel/sim/episode.h"
#include "sigel/sim/trajectory.h"
#include "tests/sim/sim_test_util.h"

namespace sigel::sim {
namespace {

using testing::DecodeText;
using testing::LoadBuiltin;
using testing::SimTest;

// swings actuator 3 (leg2's shoulder) back and forth: per half cycle LOAD 1 ms, MOVE 100 ms,
// DELAY 1 ms + 100 ms, so a period of 0.404 s
constexpr const char* kSwingLeg2 =
    "LOAD 1,3\n"
    "LOAD 3,100\n"
    "LOAD 0,120\n"
    "MOVE 1\n"
    "DELAY 3\n"
    "LOAD 0,-120\n"
    "MOVE 1\n"
    "DELAY 3\n";

Gait Walk(const Robot& robot, const char* program, double seconds) {
  Episode episode(robot);
  SimulationDef sim;
  sim.duration = seconds;
  Trajectory trajectory(robot, 60.0, false);
  episode.Run(robot, DecodeText(program), sim, FitnessDef{}, &trajectory);
  return DescribeGait(robot, trajectory);
}

const LimbGait& Limb(const Gait& g, const std::string& name) {
  for (const LimbGait& l : g.limbs) {
    if (l.name == name) return l;
  }
  ADD_FAILURE() << "no limb " << name;
  return g.limbs.front();
}

TEST_F(SimTest, GaitFindsTheQuadrupedsFourLegsWithTheirJoints) {
  const Robot robot = LoadBuiltin("quadruped");
  const Gait g = Walk(robot, "NOP\n", 2.0);
  ASSERT_EQ(g.limbs.size(), 4u);
  for (int leg = 1; leg <= 4; ++leg) {
    const LimbGait& l = g.limbs[static_cast<std::size_t>(leg - 1)];
    EXPECT_EQ(l.name, "leg" + std::to_string(leg) + "_hip");
    ASSERT_EQ(l.joints.size(), 3u);
    EXPECT_EQ(l.joints[0].name, "leg" + std::to_string(leg) + "_shoulder");
    EXPECT_TRUE(l.joints[0].angular);
  }
  EXPECT_EQ(g.frames, 121);
  EXPECT_NEAR(g.seconds, 2.0, 1e-9);
}

TEST_F(SimTest, GaitOfAnIdleRobotIsStillAndStandsOnAllFeet) {
  const Robot robot = LoadBuiltin("quadruped");
  const Gait g = Walk(robot, "NOP\n", 3.0);
  for (const LimbGait& l : g.limbs) {
    EXPECT_FALSE(l.moves) << l.name;
    EXPECT_FALSE(l.driven) << l.name;
    EXPECT_EQ(l.period, 0.0) << l.name;
    EXPECT_EQ(l.touchdowns, 0) << l.name;
    EXPECT_DOUBLE_EQ(l.ground_share, 1.0) << l.name;
  }
  EXPECT_LT(std::abs(g.forward), 0.01);
  EXPECT_LT(g.height_max - g.height_min, 0.01);
}

TEST_F(SimTest, GaitMeasuresTheDrivenLegsSwingAndItsPeriod) {
  const Robot robot = LoadBuiltin("quadruped");
  const Gait g = Walk(robot, kSwingLeg2, 8.0);
  const LimbGait& driven = Limb(g, "leg2_hip");
  EXPECT_TRUE(driven.moves);
  EXPECT_TRUE(driven.driven);
  EXPECT_GT(driven.joints[0].command_span, 0.9);
  // the other legs swing only as the body rocks: their commands stay at rest
  for (const char* other : {"leg1_hip", "leg3_hip", "leg4_hip"}) EXPECT_FALSE(Limb(g, other).driven) << other;
  EXPECT_NEAR(driven.period, 0.404, 0.02);
  // the driven shoulder swings wider than any other joint, which only follow the rocking body
  const double shoulder = driven.joints[0].range;
  EXPECT_GT(shoulder, 40.0);
  for (const LimbGait& l : g.limbs) {
    for (const JointSwing& s : l.joints) {
      if (s.name != "leg2_shoulder") {
        EXPECT_LT(s.range, shoulder) << s.name;
      }
    }
  }
  // the driven leg leaves the ground and lands again, once or twice a period
  EXPECT_LT(driven.ground_share, 0.9);
  EXPECT_GE(driven.touchdowns, 8);
}

TEST_F(SimTest, GaitNamesTheStiffLegsJointsLockedAndStill) {
  RobotDef def;
  def.model = "quadruped";
  def.lock_joints = {"leg1_shoulder", "leg1_knee", "leg1_ankle"};
  const Robot robot = Robot::Load(def);
  // drive every actuator in turn: the locked ones stay where they are
  const Gait g = Walk(robot, testing::kCycleActuators, 4.0);
  const LimbGait& stiff = Limb(g, "leg1_hip");
  EXPECT_FALSE(stiff.moves);
  EXPECT_FALSE(stiff.driven);
  for (const JointSwing& s : stiff.joints) {
    EXPECT_TRUE(s.locked) << s.name;
    EXPECT_LT(s.range, kMovingDegrees) << s.name;
  }
  EXPECT_TRUE(Limb(g, "leg2_hip").driven);
  const std::string text = FormatGait(g);
  EXPECT_NE(text.find("leg1_shoulder locked"), std::string::npos) << text;
  EXPECT_NE(text.find("leg2_hip  driven"), std::string::npos) << text;
}

TEST_F(SimTest, GaitCountsARollThroughUpsideDownAsWhatItTurned) {
  const Robot robot = LoadBuiltin("quadruped");
  const mjModel& m = robot.model();
  const DataPtr data = MakeData(m);
  robot.Reset(*data);
  Trajectory trajectory(robot, 10.0, false);
  // the torso rolls from 170 to 190 degrees about x: the wrapped angle jumps from 170 to -170
  for (int f = 0; f <= 4; ++f) {
    data->time = 0.1 * f;
    const double half = (170.0 + 5.0 * f) * std::numbers::pi / 360.0;
    double* q = data->xquat + 4 * robot.torso();
    q[0] = std::cos(half), q[1] = std::sin(half), q[2] = 0.0, q[3] = 0.0;
    trajectory.Record(*data, {});
  }
  const Gait g = DescribeGait(robot, trajectory);
  EXPECT_EQ(g.frames, 5);
  EXPECT_NEAR(g.roll_range, 20.0, 1e-6);
}

// drives actuators 3 (the piston) and 4 (the tendon) back and forth, 0.2 s each way
constexpr const char* kDrivePistonAndTendon =
    "LOAD 1,3\n"
    "LOAD 2,4\n"
    "LOAD 3,100\n"
    "LOAD 0,120\n"
    "MOVE 1\n"
    "MOVE 2\n"
    "DELAY 3\n"
    "LOAD 0,-120\n"
    "MOVE 1\n"
    "MOVE 2\n"
    "DELAY 3\n";

TEST_F(SimTest, GaitCutsLimbsWhereTheyBranchAndSkipsJointlessBodies) {
  RobotDef def;
  def.model = testing::DataPath("gait_limbs.xml");
  const Robot robot = Robot::Load(def);
  const Gait g = Walk(robot, kDrivePistonAndTendon, 4.0);
  std::vector<std::string> names;
  for (const LimbGait& l : g.limbs) names.push_back(l.name);
  EXPECT_EQ(names, (std::vector<std::string>{"hub", "toe_a", "toe_b", "slider", "tendon_leg"}));
  ASSERT_EQ(Limb(g, "hub").joints.size(), 1u);
  EXPECT_EQ(Limb(g, "hub").joints[0].name, "hub_yaw");
  ASSERT_EQ(Limb(g, "toe_a").joints.size(), 1u);
  EXPECT_EQ(Limb(g, "toe_a").joints[0].name, "a");
}

TEST_F(SimTest, GaitSeesSlidesInMetresAndActuatorsOnTendons) {
  RobotDef def;
  def.model = testing::DataPath("gait_limbs.xml");
  const Robot robot = Robot::Load(def);
  const Gait g = Walk(robot, kDrivePistonAndTendon, 4.0);
  const JointSwing& piston = Limb(g, "slider").joints.at(0);
  EXPECT_FALSE(piston.angular);
  EXPECT_GT(piston.range, 0.01);
  EXPECT_LT(piston.range, 0.1);
  // the tendon's motor drives the joint the tendon spans
  EXPECT_TRUE(Limb(g, "tendon_leg").driven);
  EXPECT_GT(Limb(g, "tendon_leg").joints.at(0).command_span, 0.9);
  EXPECT_FALSE(Limb(g, "hub").driven);
  EXPECT_NEAR(Limb(g, "hub").joints.at(0).command_span, 0.0, 1e-12);
  const std::string text = FormatGait(g);
  EXPECT_NE(text.find(fmt::format("piston {:.0f} cm", piston.range * 100.0)), std::string::npos) << text;
  EXPECT_NE(text.find("hub_yaw"), std::string::npos) << text;
}

TEST_F(SimTest, GaitStopsAtTheFirstNonFiniteFrame) {
  const Robot robot = LoadBuiltin("quadruped");
  const mjModel& m = robot.model();
  const DataPtr data = MakeData(m);
  robot.Reset(*data);
  Trajectory trajectory(robot, 10.0, false);
  for (int f = 0; f <= 5; ++f) {
    data->time = 0.1 * f;
    // the shoulder swings through 20 degrees; the last frame is a blown-up simulation's
    data->qpos[7] = (f % 2 == 0 ? 0.1745 : -0.1745) * (f == 5 ? std::nan("") : 1.0);
    trajectory.Record(*data, {});
  }
  const Gait g = DescribeGait(robot, trajectory);
  EXPECT_EQ(g.frames, 5);
  EXPECT_EQ(g.recorded, 6);
  EXPECT_NEAR(g.seconds, 0.4, 1e-9);
  EXPECT_NEAR(g.limbs.at(0).joints.at(0).range, 20.0, 0.01);
  EXPECT_NE(FormatGait(g).find("blew up after these 5 of 6 frames"), std::string::npos) << FormatGait(g);
}

TEST_F(SimTest, GaitOfUnderTwoFramesSaysSo) {
  const Robot robot = LoadBuiltin("quadruped");
  const Trajectory none(robot, 0.0, false);
  const Gait g = DescribeGait(robot, none);
  EXPECT_EQ(g.frames, 0);
  EXPECT_TRUE(g.limbs.empty());
  EXPECT_NE(FormatGait(g).find("too few"), std::string::npos);

  const Gait one = Walk(robot, "NOP\n", 0.01);  // 60 frames/s: only the frame at t = 0
  EXPECT_EQ(one.frames, 1);
  EXPECT_TRUE(one.limbs.empty());
}

TEST_F(SimTest, GaitCountsNoTouchdownForTheFirstLandingOrJitter) {
  const Robot robot = LoadBuiltin("quadruped");
  const mjModel& m = robot.model();
  // a geom of leg 1 and one of the world (the floor)
  const int hip = mj_name2id(&m, mjOBJ_BODY, "leg1_hip");
  int foot = -1;
  int floor = -1;
  for (int k = 0; k < m.ngeom; ++k) {
    int b = m.geom_bodyid[k];
    if (b == 0) floor = k;
    while (b > 0 && b != hip) b = m.body_parentid[b];
    if (b == hip) foot = k;
  }
  ASSERT_GE(foot, 0);
  ASSERT_GE(floor, 0);
  const DataPtr data = MakeData(m);
  robot.Reset(*data);
  Trajectory trajectory(robot, 100.0, false);
  // frames 10 ms apart: in the air from the start, down, 20 ms up (jitter), down, 100 ms up, down
  const std::string ground =
      "aaadddddaaddddd"
      "aaaaaaaaaa"
      "ddddd";
  for (std::size_t f = 0; f < ground.size(); ++f) {
    data->time = 0.01 * static_cast<double>(f);
    data->ncon = ground[f] == 'd' ? 1 : 0;
    data->contact[0].geom1 = floor;
    data->contact[0].geom2 = foot;
    trajectory.Record(*data, {});
  }
  data->ncon = 0;
  const Gait g = DescribeGait(robot, trajectory);
  EXPECT_EQ(Limb(g, "leg1_hip").touchdowns, 1);
  EXPECT_NEAR(Limb(g, "leg1_hip").ground_share, 15.0 / 30.0, 1e-12);
  EXPECT_EQ(Limb(g, "leg2_hip").touchdowns, 0);
  EXPECT_EQ(Limb(g, "leg2_hip").ground_share, 0.0);
}

}  // namespace
}  // namespace sigel::sim
