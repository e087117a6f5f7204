#include "sigel/sim/robot.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/trajectory.h"
#include "tests/sim/sim_test_util.h"

namespace sigel::sim {
namespace {

using testing::DataPath;
using testing::DecodeText;
using testing::kCycleActuators;
using testing::LoadBuiltin;
using testing::SimTest;

const std::vector<std::string> kPaperRobots = {"hopper", "caterpillar", "biped", "tripod", "quadruped", "hexapod"};

class BuiltinRobot : public SimTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(BuiltinRobot, StandsStillForFiveSecondsUnderZeroTorque) {
  const Robot robot = LoadBuiltin(GetParam());
  const mjModel& m = robot.model();
  const DataPtr d = MakeData(m);
  robot.Reset(*d);
  const auto settle = static_cast<int>(0.5 / m.opt.timestep);
  const auto steps = static_cast<int>(5.0 / m.opt.timestep);
  for (int i = 0; i < settle; ++i) mj_step(&m, d.get());
  const double x0 = d->xpos[3 * robot.torso()];
  const double y0 = d->xpos[3 * robot.torso() + 1];
  const double z0 = d->xpos[3 * robot.torso() + 2];
  double worst_z = 0.0;
  double worst_xy = 0.0;
  for (int i = 0; i < steps; ++i) {
    for (int a = 0; a < m.nu; ++a) d->ctrl[a] = 0.0;
    mj_step(&m, d.get());
    const mjtNum* p = d->xpos + 3 * robot.torso();
    worst_z = std::max(worst_z, std::abs(p[2] - z0));
    worst_xy = std::max(worst_xy, std::hypot(p[0] - x0, p[1] - y0));
  }
  EXPECT_GT(z0, 0.02);
  EXPECT_LT(worst_z, 2e-3) << "torso height not steady";
  EXPECT_LT(worst_xy, 2e-3) << "torso drifts";
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "warning " << w;
}

TEST_P(BuiltinRobot, EveryJointIsMovedByAScriptedProgram) {
  const Robot robot = LoadBuiltin(GetParam());
  Episode episode(robot);
  Trajectory trace(robot, 0.0, true);
  SimulationDef sim;
  sim.duration = 5.0;
  const EpisodeResult r = episode.Run(robot, DecodeText(kCycleActuators), sim, FitnessDef{}, &trace);
  EXPECT_EQ(r.end_reason, EndReason::kDuration);
  ASSERT_EQ(robot.channels().size(), robot.actuators().size());
  // every joint-angle channel sweeps a visible part of its range
  const std::size_t n = robot.channels().size();
  for (std::size_t c = 0; c < n; ++c) {
    double lo = 1.0;
    double hi = 0.0;
    for (std::size_t s = 0; s < trace.traced_steps(); ++s) {
      lo = std::min(lo, trace.sensors()[s * n + c]);
      hi = std::max(hi, trace.sensors()[s * n + c]);
    }
    EXPECT_GT(hi - lo, 0.05) << robot.channels()[c].name;
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, BuiltinRobot, ::testing::ValuesIn(kPaperRobots));

TEST_F(SimTest, BuiltinsHaveThePapersLinksAndJoints) {
  const std::vector<std::pair<std::string, int>> links_and_hinges = {
      {"hopper", 1}, {"caterpillar", 3}, {"biped", 6}, {"tripod", 9}, {"quadruped", 12}, {"hexapod", 18}};
  for (const auto& [name, hinges] : links_and_hinges) {
    const Robot robot = LoadBuiltin(name);
    EXPECT_EQ(robot.model().nbody - 1, hinges + 1) << name;  // a tree: one more link than hinges
    EXPECT_EQ(static_cast<int>(robot.actuators().size()), hinges) << name;
    EXPECT_EQ(robot.model().njnt, hinges + 1) << name;  // plus the free root
  }
  const std::vector<std::string> names = BuiltinRobotNames();
  for (const std::string& name : kPaperRobots) EXPECT_NE(std::find(names.begin(), names.end(), name), names.end());
}

TEST(RobotModel, IsABuiltinNameWithoutSlashOrDot) {
  for (const std::string& name : BuiltinRobotNames()) EXPECT_TRUE(IsBuiltinRobotName(name)) << name;
  EXPECT_TRUE(IsBuiltinRobotName("no_such_robot"));  // a built-in name, which Load then refuses
  for (const char* path : {"robots/quadruped.xml", "quadruped.xml", "arm.urdf", "./quadruped", "/tmp/q"}) {
    EXPECT_FALSE(IsBuiltinRobotName(path)) << path;
    EXPECT_EQ(ResolveRobotPath(path), path);
  }
}

class LeggedRobot : public SimTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(LeggedRobot, CanLiftALeg) {
  const Robot robot = LoadBuiltin(GetParam());
  const int shin = mj_name2id(&robot.model(), mjOBJ_BODY, "leg1_shin");
  ASSERT_GE(shin, 0);
  Episode episode(robot);
  Trajectory frames(robot, 50.0, false);
  SimulationDef sim;
  sim.duration = 1.0;
  // full torque on actuator 1, the knee of leg 1, over and over
  episode.Run(robot, DecodeText("LOAD 0,127\nLOAD 1,1\nMOVE 1\n"), sim, FitnessDef{}, &frames);
  // the lift relative to the torso: a biped lifting a leg also tips over
  const auto bodies = static_cast<std::size_t>(robot.model().nbody - 1);
  const auto z = [&](std::size_t f, int body) {
    return frames.poses()[(f * bodies + static_cast<std::size_t>(body - 1)) * 7 + 2];
  };
  double highest = 0.0;
  for (std::size_t f = 0; f < frames.frames(); ++f) {
    highest = std::max(highest, (z(f, shin) - z(f, robot.torso())) - (z(0, shin) - z(0, robot.torso())));
  }
  EXPECT_GT(highest, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Paper, LeggedRobot, ::testing::Values("biped", "tripod", "quadruped", "hexapod"));

// the largest deviation of each joint from its start angle during a scripted run
std::vector<double> JointExcursions(const Robot& robot) {
  Episode episode(robot);
  Trajectory trace(robot, 0.0, true);
  SimulationDef sim;
  sim.duration = 3.0;
  episode.Run(robot, DecodeText(kCycleActuators), sim, FitnessDef{}, &trace);
  const std::size_t n = robot.channels().size();
  std::vector<double> out(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    const SensorChannel& ch = robot.channels()[c];
    for (std::size_t s = 0; s < trace.traced_steps(); ++s) {
      out[c] = std::max(out[c], std::abs(trace.sensors()[s * n + c] - trace.sensors()[c]) * (ch.hi - ch.lo));
    }
  }
  return out;
}

TEST_F(SimTest, LockJointsFreezesTheStiffLeg) {
  RobotDef def;
  def.model = "quadruped";
  def.lock_joints = {"leg1_shoulder", "leg1_knee", "leg1_ankle"};
  const Robot stiff = Robot::Load(def);
  const std::vector<double> free_moves = JointExcursions(LoadBuiltin("quadruped"));
  const std::vector<double> stiff_moves = JointExcursions(stiff);
  ASSERT_EQ(stiff.locked_joints().size(), 3u);
  // the same numbering: programs of the four-legged robot drive the stiff-leg one unchanged
  ASSERT_EQ(stiff.actuators().size(), 12u);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_GT(free_moves[c], 0.2) << c;
    EXPECT_LT(stiff_moves[c], 0.01) << c;  // radians
  }
  for (std::size_t c = 3; c < 12; ++c) EXPECT_GT(stiff_moves[c], 0.2) << c;
}

TEST_F(SimTest, UrdfGetsAFreeBaseAFloorAndMotors) {
  RobotDef def;
  def.model = DataPath("arm.urdf");
  const Robot robot = Robot::Load(def);
  ASSERT_EQ(robot.actuators().size(), 2u);
  EXPECT_EQ(robot.actuators()[0].name, "sigel_motor_shoulder");
  EXPECT_EQ(robot.actuators()[1].name, "sigel_motor_elbow");
  EXPECT_EQ(robot.name(), "arm");  // the URDF's robot name
  EXPECT_EQ(std::string(mj_id2name(&robot.model(), mjOBJ_BODY, robot.torso())), "base");
  EXPECT_NEAR(robot.mass(), 2.5, 1e-9);  // the base keeps its own mass
  // the continuous elbow reads over [-pi, pi]
  EXPECT_NEAR(robot.channels()[1].hi - robot.channels()[1].lo, 2 * std::numbers::pi, 1e-12);
  // it rests on the floor and the motors move it
  const std::vector<double> moves = JointExcursions(robot);
  EXPECT_GT(moves[0], 0.1);
  EXPECT_GT(moves[1], 0.1);
  const DataPtr d = MakeData(robot.model());
  robot.Reset(*d);
  for (int i = 0; i < 1000; ++i) mj_step(&robot.model(), d.get());
  EXPECT_NEAR(d->xpos[3 * robot.torso() + 2], 0.05, 0.01);
}

// the largest distance of a mesh's vertices from its centre (MuJoCo turns meshes to their
// principal axes; this does not change)
double MeshRadius(const mjModel& m, const char* mesh) {
  const int id = mj_name2id(&m, mjOBJ_MESH, mesh);
  EXPECT_GE(id, 0) << mesh;
  double w = 0.0;
  for (int v = m.mesh_vertadr[id]; id >= 0 && v < m.mesh_vertadr[id] + m.mesh_vertnum[id]; ++v) {
    const float* p = m.mesh_vert + 3 * v;
    w = std::max(w, std::sqrt(static_cast<double>(p[0] * p[0] + p[1] * p[1] + p[2] * p[2])));
  }
  return w;
}

TEST_F(SimTest, UrdfMeshesAreFoundThroughPackagesSubFoldersAndFileNames) {
  RobotDef def;
  def.model = DataPath("mesh_robot/urdf/mesh_robot.urdf");
  const Robot robot = Robot::Load(def);
  const mjModel& m = robot.model();
  EXPECT_EQ(robot.name(), "mesh_robot");
  EXPECT_EQ(std::string(mj_id2name(&m, mjOBJ_BODY, robot.torso())), "base");
  EXPECT_EQ(robot.actuators().size(), 4u);
  // package://mesh_robot/meshes/body.stl, meshes/head.stl (in assets/), parts/leg.obj, and the
  // two feet named foot.stl, kept apart
  ASSERT_EQ(m.nmesh, 5);
  // the boxes' half diagonals
  EXPECT_NEAR(MeshRadius(m, "body"), std::sqrt(0.15 * 0.15 + 0.1 * 0.1 + 0.03 * 0.03), 1e-6);
  EXPECT_NEAR(MeshRadius(m, "head"), std::sqrt(3 * 0.04 * 0.04), 1e-6);
  EXPECT_NEAR(MeshRadius(m, "leg"), std::sqrt(2 * 0.015 * 0.015 + 0.05 * 0.05), 1e-6);
  EXPECT_NEAR(MeshRadius(m, "foot"), std::sqrt(2 * 0.03 * 0.03 + 0.01 * 0.01), 1e-6);
  EXPECT_NEAR(MeshRadius(m, "foot_2"), std::sqrt(2 * 0.04 * 0.04 + 0.01 * 0.01), 1e-6);
}

TEST_F(SimTest, AddedPositionServosHoldTheStartPoseAndFollowMove) {
  RobotDef def;
  def.model = DataPath("mesh_robot/urdf/mesh_robot.urdf");
  def.add_actuators = AddedActuators::kPosition;
  const Robot robot = Robot::Load(def);
  ASSERT_EQ(robot.actuators().size(), 4u);
  for (const ActuatorInfo& a : robot.actuators()) {
    EXPECT_EQ(a.kind, ActuatorKind::kPosition) << a.name;
    EXPECT_DOUBLE_EQ(a.lo, -0.8);  // the joint's range
    EXPECT_DOUBLE_EQ(a.hi, 0.8);
    EXPECT_DOUBLE_EQ(a.rest, 0.0);  // the start angle
  }
  EXPECT_EQ(robot.actuators()[0].name, "sigel_servo_front_left_hip");
  EXPECT_TRUE(robot.settle().at_rest);
  EXPECT_NEAR(robot.settle().torso_height, 0.12, 0.01);  // standing on its legs
  // one MOVE to about +0.4 rad on the front left hip, then nothing but time
  Episode episode(robot);
  Trajectory trace(robot, 0.0, true);
  SimulationDef sim;
  sim.duration = 2.0;
  episode.Run(robot, DecodeText("CMP 0,0\nLOAD 0,64\nLOAD 1,0\nMOVE 1\nLOAD 3,127\nDELAY 3\nJMP -2\n"), sim,
              FitnessDef{}, &trace);
  const double target = robot.Control(0, 64.0 / 127.0);
  const std::size_t last = trace.traced_steps() - 1;
  EXPECT_DOUBLE_EQ(trace.controls()[last * 4], target);
  EXPECT_NEAR(episode.data().qpos[robot.model().jnt_qposadr[robot.channels()[0].id]], target, 0.05);
}

TEST_F(SimTest, MjcfWithoutActuatorsGetsAMotorPerHinge) {
  RobotDef def;
  def.model = DataPath("no_actuators.xml");
  def.motor_torque = 0.7;
  const Robot robot = Robot::Load(def);
  ASSERT_EQ(robot.actuators().size(), 2u);
  EXPECT_EQ(robot.model().actuator_gear[0], 0.7);
  const std::vector<double> moves = JointExcursions(robot);
  EXPECT_GT(moves[0], 0.1);
  EXPECT_GT(moves[1], 0.1);
}

TEST_F(SimTest, AddedMotorsDriveTheRobotsHingesOnlyNotThoseOfOtherBodies) {
  RobotDef def;
  def.model = DataPath("robot_and_lidded_box.xml");
  def.torso = "robot";
  const Robot robot = Robot::Load(def);
  ASSERT_EQ(robot.actuators().size(), 2u);
  EXPECT_EQ(robot.actuators()[0].name, "sigel_motor_flap1");
  EXPECT_EQ(robot.actuators()[1].name, "sigel_motor_flap2");
  EXPECT_EQ(std::string(mj_id2name(&robot.model(), mjOBJ_BODY, robot.torso())), "robot");
}

TEST_F(SimTest, PositionAndMotorActuatorsBothFollowMove) {
  RobotDef def;
  def.model = DataPath("position_servo.xml");
  const Robot robot = Robot::Load(def);
  ASSERT_EQ(robot.actuators().size(), 2u);
  EXPECT_EQ(robot.actuators()[0].kind, ActuatorKind::kPosition);
  EXPECT_EQ(robot.actuators()[1].kind, ActuatorKind::kForce);
  EXPECT_DOUBLE_EQ(robot.Control(0, 1.0), 0.8);
  EXPECT_DOUBLE_EQ(robot.Control(0, -1.0), -0.8);
  EXPECT_DOUBLE_EQ(robot.Control(0, 0.0), 0.0);
  Episode episode(robot);
  Trajectory trace(robot, 0.0, true);
  SimulationDef sim;
  sim.duration = 3.0;
  // one MOVE of +1 to the servo, one to the motor, then nothing but time
  episode.Run(robot,
              DecodeText("CMP 0,0\nLOAD 0,127\nLOAD 1,0\nMOVE 1\nLOAD 1,1\nMOVE 1\nLOAD 3,127\nDELAY 3\nJMP -2\n"), sim,
              FitnessDef{}, &trace);
  const std::vector<double>& ctrl = trace.controls();
  const std::size_t last = trace.traced_steps() - 1;
  EXPECT_DOUBLE_EQ(ctrl[last * 2], 0.8);      // the position target holds
  EXPECT_DOUBLE_EQ(ctrl[last * 2 + 1], 0.0);  // the torque has returned to 0 after move_time
  // the servo reached its target: reading (q - lo) / (hi - lo) for q = 0.8 on [-1, 1]
  EXPECT_NEAR(trace.sensors()[last * 2], 0.9, 0.02);
}

// the start state Reset gives
struct Start {
  std::vector<double> qpos, qvel;
  double torso_z = 0.0;
};

Start StartOf(const Robot& robot) {
  const DataPtr d = MakeData(robot.model());
  robot.Reset(*d);
  return {{d->qpos, d->qpos + robot.model().nq}, {d->qvel, d->qvel + robot.model().nv}, d->xpos[3 * robot.torso() + 2]};
}

TEST_F(SimTest, StartPoseIsTheKeyframeNamedElseHomeElseQpos0) {
  RobotDef def;
  def.model = DataPath("keyframe_home.xml");
  def.settle_time = 0.0;  // the pose itself
  const Robot home = Robot::Load(def);
  EXPECT_EQ(home.settle().pose, "keyframe \"home\"");
  EXPECT_FALSE(home.settle().ran);
  EXPECT_DOUBLE_EQ(StartOf(home).torso_z, 0.3);
  EXPECT_DOUBLE_EQ(StartOf(home).qpos[7], 0.5);
  const DataPtr d = MakeData(home.model());
  home.Reset(*d);
  std::vector<double> s(home.channels().size());
  home.ReadSensors(*d, s);
  EXPECT_DOUBLE_EQ(s[0], 0.75);  // (0.5 + 1) / 2
  def.keyframe = "crouch";
  const Robot crouch = Robot::Load(def);
  EXPECT_EQ(crouch.settle().pose, "keyframe \"crouch\"");
  EXPECT_DOUBLE_EQ(StartOf(crouch).qpos[7], -0.5);
  def.keyframe = "jump";
  try {
    Robot::Load(def);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              def.model + ": robot.keyframe = \"jump\": no such keyframe (keyframes: home, crouch)");
  }
  // without a keyframe, qpos0
  def.model = DataPath("no_actuators.xml");
  def.keyframe = "";
  const Robot plain = Robot::Load(def);
  EXPECT_EQ(plain.settle().pose, "qpos0");
  EXPECT_DOUBLE_EQ(StartOf(plain).torso_z, 0.1);
  EXPECT_EQ(DescribeSettle(plain.settle()).find("keyframes"), std::string::npos);
  // keyframes, none "home": qpos0, and the description names them
  def.model = DataPath("named_keyframes.xml");
  const Robot unnamed = Robot::Load(def);
  EXPECT_EQ(unnamed.settle().pose, "qpos0");
  EXPECT_NE(DescribeSettle(unnamed.settle()).find("(the model's keyframes: lying, up; robot.keyframe starts from one)"),
            std::string::npos)
      << DescribeSettle(unnamed.settle());
}

TEST_F(SimTest, ARobotInTheAirSettlesOnTheFloorBeforeItsFirstEpisode) {
  RobotDef def;
  def.model = DataPath("keyframe_home.xml");
  const Robot robot = Robot::Load(def);
  const SettleReport& r = robot.settle();
  EXPECT_TRUE(r.ran);
  EXPECT_TRUE(r.at_rest);
  EXPECT_FALSE(r.warning());
  EXPECT_GT(r.seconds, 0.2);  // falling 0.25 m takes that long
  EXPECT_LT(r.seconds, 2.0);
  const Start start = StartOf(robot);
  EXPECT_NEAR(start.torso_z, 0.05, 0.005);  // the box rests on its half height
  EXPECT_DOUBLE_EQ(r.torso_height, start.torso_z);
  for (double v : start.qvel) EXPECT_LT(std::abs(v), kRestSpeed);
  EXPECT_EQ(
      DescribeSettle(r).rfind(fmt::format("keyframe \"home\", settled in {:.2f} s at torso height 0.05", r.seconds), 0),
      0u)
      << DescribeSettle(r);
  // the settled height is the reference of the height band: standing still stays inside it
  Episode episode(robot);
  SimulationDef sim;
  sim.duration = 3.0;
  FitnessDef fitness;
  fitness.height_band = 0.01;
  EXPECT_EQ(episode.Run(robot, DecodeText("LOAD 0,0\n"), sim, fitness).end_reason, EndReason::kDuration);
}

TEST_F(SimTest, TheSettledStartIsThePureResultOfModelAndSettings) {
  RobotDef def;
  def.model = DataPath("keyframe_home.xml");
  const Start a = StartOf(Robot::Load(def));
  const Start b = StartOf(Robot::Load(def));
  EXPECT_EQ(a.qpos, b.qpos);  // bit for bit
  EXPECT_EQ(a.qvel, b.qvel);
  def.settle_time = 0.1;  // a shorter settle ends elsewhere
  EXPECT_NE(StartOf(Robot::Load(def)).qpos, a.qpos);
}

TEST_F(SimTest, PositionActuatorsIdleAtTheStartPoseOrTheKeyframesCtrl) {
  RobotDef def;
  def.model = DataPath("servo_pose.xml");
  const Robot home = Robot::Load(def);
  ASSERT_EQ(home.actuators().size(), 2u);
  EXPECT_DOUBLE_EQ(home.actuators()[0].rest, 0.4);
  EXPECT_DOUBLE_EQ(home.actuators()[1].rest, -0.3);
  EXPECT_TRUE(home.settle().at_rest);
  EXPECT_NEAR(StartOf(home).qpos[7], 0.4, 0.01);  // held, not pulled back to qpos0
  EXPECT_NEAR(StartOf(home).qpos[8], -0.3, 0.01);
  def.keyframe = "reach";
  const Robot reach = Robot::Load(def);
  EXPECT_DOUBLE_EQ(reach.actuators()[0].rest, 0.2);
  EXPECT_DOUBLE_EQ(reach.actuators()[1].rest, 0.7);
  EXPECT_NEAR(StartOf(reach).qpos[8], 0.7, 0.01);  // settled at the keyframe's ctrl
  // a force actuator idles at 0
  def.model = DataPath("position_servo.xml");
  def.keyframe = "";
  EXPECT_DOUBLE_EQ(Robot::Load(def).actuators()[1].rest, 0.0);
}

TEST_F(SimTest, ARobotThatDoesNotComeToRestIsAWarningNotAnError) {
  RobotDef def;
  def.model = DataPath("swinging.xml");
  def.settle_time = 0.5;
  const Robot robot = Robot::Load(def);
  EXPECT_FALSE(robot.settle().at_rest);
  EXPECT_TRUE(robot.settle().warning());
  EXPECT_DOUBLE_EQ(robot.settle().seconds, 0.5);
  EXPECT_NE(DescribeSettle(robot.settle()).find("qpos0, did not come to rest in 0.5 s (max speed "), std::string::npos)
      << DescribeSettle(robot.settle());
  EXPECT_NE(DescribeSettle(robot.settle()).find(" rad/s at joint swing), torso height 1.000 m"), std::string::npos)
      << DescribeSettle(robot.settle());
}

TEST_F(SimTest, APlanarRootKeepsItsOwnJointsAndIsTheTorso) {
  RobotDef def;
  def.model = DataPath("planar_walker.xml");
  const Robot robot = Robot::Load(def);
  const mjModel& m = robot.model();
  EXPECT_EQ(m.nbody, 4);  // world, torso, two legs: no body added
  EXPECT_EQ(m.njnt, 5);   // slide x, slide z, hinge y, two hips: no free joint added
  EXPECT_EQ(std::string(mj_id2name(&m, mjOBJ_BODY, robot.torso())), "torso");
  EXPECT_EQ(robot.name(), "planar_walker");  // no model name: the file's
  // it stands on its legs instead of falling through the floor
  const DataPtr d = MakeData(m);
  robot.Reset(*d);
  for (int i = 0; i < 1000; ++i) mj_step(&m, d.get());
  EXPECT_GT(d->xpos[3 * robot.torso() + 2], 0.15);
}

TEST_F(SimTest, ARootWithoutJointsIsFreedAndSettlesOnTheFloor) {
  RobotDef def;
  def.model = DataPath("fixed_base.xml");
  const Robot robot = Robot::Load(def);
  const mjModel& m = robot.model();
  EXPECT_EQ(std::string(mj_id2name(&m, mjOBJ_JOINT, m.body_jntadr[robot.torso()])), "sigel_base");
  EXPECT_EQ(m.jnt_type[m.body_jntadr[robot.torso()]], mjJNT_FREE);
  EXPECT_TRUE(robot.settle().at_rest);
  EXPECT_NEAR(robot.settle().torso_height, 0.1, 0.005);  // on its legs: 0.1 m long, hinged at the chassis
}

// the free joint sigel adds to a welded root starts the robot 1 cm above the floor: the lowest
// geom's bounding sphere, in the model's own pose, clears z = 0 by that much
TEST_F(SimTest, AFreedRootStartsItsLowestGeomACentimetreAboveTheFloor) {
  RobotDef def;
  def.model = DataPath("fixed_base.xml");
  const Robot robot = Robot::Load(def);
  const mjModel& m = robot.model();
  const DataPtr d = MakeData(m);
  mj_forward(&m, d.get());  // qpos0: the prepared model's pose, before any settling
  double lowest = 1e9;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_type[g] == mjGEOM_PLANE) continue;
    lowest = std::min(lowest, d->geom_xpos[3 * g + 2] - m.geom_rbound[g]);
  }
  EXPECT_NEAR(lowest, 0.01, 1e-9);
}

// robot.torso names a body of the robot: the world is none, though MuJoCo names it "world"
TEST_F(SimTest, TheWorldIsNotATorso) {
  RobotDef def;
  def.model = DataPath("robot_and_ball.xml");
  def.torso = "world";
  try {
    Robot::Load(def);
    ADD_FAILURE() << "loaded with the world as its torso";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.torso = \"world\": no such body"), std::string::npos) << e.what();
  }
}

TEST_F(SimTest, OfTwoFreeBodiesTheTorsoIsTheOneWithTheActuatedJoints) {
  RobotDef def;
  def.model = DataPath("robot_and_ball.xml");
  const Robot robot = Robot::Load(def);
  EXPECT_EQ(std::string(mj_id2name(&robot.model(), mjOBJ_BODY, robot.torso())), "robot");
  EXPECT_EQ(robot.name(), "robot and ball");  // the model's own name
  EXPECT_NEAR(robot.mass(), 1.1, 1e-9);       // the robot's, not the ball's
  // of two robots, the one named
  def.model = DataPath("broken/two_robots.xml");
  def.torso = "right";
  const Robot right = Robot::Load(def);
  EXPECT_EQ(std::string(mj_id2name(&right.model(), mjOBJ_BODY, right.torso())), "right");
}

TEST_F(SimTest, OptionalChannelsReadOrientationAndContacts) {
  RobotDef def;
  def.model = "quadruped";
  def.sense_orientation = true;
  def.sense_contacts = true;
  const Robot robot = Robot::Load(def);
  ASSERT_EQ(robot.channels().size(), 12u + 2u + 4u);
  const DataPtr d = MakeData(robot.model());
  robot.Reset(*d);
  for (int i = 0; i < 500; ++i) mj_step(&robot.model(), d.get());
  std::vector<double> s(robot.channels().size());
  robot.ReadSensors(*d, s);
  EXPECT_NEAR(s[12], 0.5, 0.01);                                                           // level: pitch 0
  EXPECT_NEAR(s[13], 0.5, 0.01);                                                           // roll 0
  for (std::size_t c = 14; c < 18; ++c) EXPECT_EQ(s[c], 1.0) << robot.channels()[c].name;  // feet down
  for (std::size_t c = 0; c < 12; ++c) EXPECT_TRUE(s[c] > 0.0 && s[c] < 1.0);
}

struct BrokenModel {
  const char* file;
  const char* message;
};

void PrintTo(const BrokenModel& b, std::ostream* os) { *os << b.file; }

class BrokenModels : public SimTest, public ::testing::WithParamInterface<BrokenModel> {};

TEST_P(BrokenModels, GiveAClearErrorNamingTheFile) {
  RobotDef def;
  def.model = DataPath(std::string("broken/") + GetParam().file);
  try {
    Robot::Load(def);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(def.model + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(GetParam().message), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BrokenModels,
    ::testing::Values(
        BrokenModel{"missing.xml", "robot model file not found"}, BrokenModel{"empty.xml", "XML_ERROR_EMPTY_DOCUMENT"},
        BrokenModel{"not_xml.xml", "XML_ERROR_PARSING_TEXT"},
        BrokenModel{"unclosed_tag.xml", "XML_ERROR_MISMATCHED_ELEMENT"},
        BrokenModel{"wrong_root.xml", "Unrecognized XML model type"},
        BrokenModel{"unknown_element.xml", "unrecognized element"},
        BrokenModel{"unknown_attribute.xml", "unrecognized attribute: 'colour'"},
        BrokenModel{"bad_geom_type.xml", "invalid keyword: 'pyramid'"}, BrokenModel{"negative_mass.xml", "negative"},
        BrokenModel{"massless_body.xml", "mass and inertia of moving bodies"},
        BrokenModel{"actuator_missing_joint.xml", "unknown transmission target 'knee'"},
        BrokenModel{"duplicate_names.xml", "repeated name"}, BrokenModel{"missing_mesh.xml", "no_such_leg.stl"},
        BrokenModel{"missing_include.xml", "no_such_part.xml"},
        BrokenModel{"no_joints.xml", "no hinge or slide joints"}, BrokenModel{"world_only.xml", "no movable body"},
        BrokenModel{"nested_free_joint.xml", "free joint can only be used on top level"},
        BrokenModel{"two_fixed_roots.xml", "2 root bodies carry actuated joints (body 1, body 2); set robot.torso"},
        BrokenModel{"two_robots.xml", "2 root bodies carry actuated joints (\"left\", \"right\"); set robot.torso"},
        BrokenModel{"bad_number_count.xml", "too much data"},
        BrokenModel{"urdf_missing_link.urdf", "URDF joint parent or child missing"},
        BrokenModel{"urdf_massless_link.urdf", "mass and inertia of moving bodies"},
        BrokenModel{"urdf_missing_mesh.urdf",
                    "mesh \"package://nowhere/meshes/no_such_base.stl\" not found; looked for a package folder "
                    "\"nowhere\" at or above "}));

TEST_F(SimTest, BadRobotSettingsNameTheirKey) {
  RobotDef def;
  def.model = "octopus";
  EXPECT_THROW(
      {
        try {
          Robot::Load(def);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("no such built-in robot (built-in: biped, caterpillar"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      InputError);
  def.model = "quadruped";
  def.lock_joints = {"leg9_knee"};
  EXPECT_THROW(Robot::Load(def), InputError);
  def.lock_joints = {};
  def.torso = "head";
  EXPECT_THROW(Robot::Load(def), InputError);
}

}  // namespace
}  // namespace sigel::sim
