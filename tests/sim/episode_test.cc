#include "sigel/sim/episode.h"

#include <mujoco/mujoco.h>

#include <cstring>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"

#include "sigel/common/rng.h"
#include "sigel/sim/trajectory.h"
#include "sigel/vm/program_generator.h"
#include "tests/sim/sim_test_util.h"

namespace sigel::sim {
namespace {

using testing::DataPath;
using testing::DecodeText;
using testing::LoadBuiltin;
using testing::SimTest;

bool SameBits(const EpisodeResult& a, const EpisodeResult& b) {
  return std::memcmp(&a.fitness, &b.fitness, sizeof(double)) == 0 &&
         std::memcmp(&a.distance, &b.distance, sizeof(double)) == 0 && a.steps == b.steps &&
         a.end_reason == b.end_reason;
}

TEST_F(SimTest, OscillatingProgramWalksTheQuadrupedAMeasurableDistance) {
  const Robot robot = LoadBuiltin("quadruped");
  Episode episode(robot);
  SimulationDef sim;
  sim.duration = 10.0;
  const EpisodeResult r = episode.Run(
      robot,
      vm::Decode(vm::LoadProgramFile(std::string(SIGEL_SOURCE_DIR) + "/experiments/programs/oscillator.txt"), {}), sim,
      FitnessDef{});
  EXPECT_EQ(r.end_reason, EndReason::kDuration);
  EXPECT_EQ(r.steps, 5000);
  EXPECT_GT(r.distance, 0.1);
  EXPECT_DOUBLE_EQ(r.fitness, r.distance / 10.0);
}

TEST_F(SimTest, EpisodesAreBitIdenticalAcrossCallsAndThreads) {
  const Robot robot = LoadBuiltin("quadruped");
  vm::ControllerDef controller;
  controller.language = vm::Language::SigelWalking();
  SimulationDef sim;
  sim.duration = 3.0;
  std::vector<vm::DecodedProgram> programs;
  Rng rng(99);
  for (int i = 0; i < 4; ++i)
    programs.push_back(vm::Decode(vm::RandomProgram(controller.language, 100, 300, rng), controller));

  std::vector<EpisodeResult> serial;
  Episode episode(robot);
  for (const auto& p : programs) serial.push_back(episode.Run(robot, p, sim, FitnessDef{}));
  // the same episode object again, in reverse order: no state leaks from one run to the next
  for (std::size_t i = programs.size(); i-- > 0;) {
    EXPECT_TRUE(SameBits(episode.Run(robot, programs[i], sim, FitnessDef{}), serial[i])) << i;
  }
  // two threads share the read-only robot, each with its own episode
  std::vector<EpisodeResult> threaded(programs.size());
  auto work = [&](std::size_t first) {
    Episode own(robot);
    for (std::size_t i = first; i < programs.size(); i += 2)
      threaded[i] = own.Run(robot, programs[i], sim, FitnessDef{});
  };
  std::thread a(work, 0);
  std::thread b(work, 1);
  a.join();
  b.join();
  for (std::size_t i = 0; i < programs.size(); ++i) EXPECT_TRUE(SameBits(threaded[i], serial[i])) << i;
  double moved = 0.0;
  for (const auto& r : serial) moved += r.distance;
  EXPECT_GT(moved, 0.0);
}

TEST_F(SimTest, TorqueLastsMoveTimeThenReturnsToRest) {
  const Robot robot = LoadBuiltin("quadruped");
  Episode episode(robot);
  Trajectory trace(robot, 0.0, true);
  SimulationDef sim;
  sim.duration = 0.5;
  vm::ControllerDef controller;
  controller.move_time = 0.1;
  // one MOVE at t = 2 ms (after LOAD, LOAD), then a long wait
  episode.Run(robot, DecodeText("CMP 0,0\nLOAD 0,127\nMOVE 1\nLOAD 2,127\nDELAY 2\nJMP -2\n", controller), sim,
              FitnessDef{}, &trace);
  const std::size_t nu = robot.actuators().size();
  auto ctrl0 = [&](std::size_t row) { return trace.controls()[row * nu]; };
  // row k + 1 is step k, covering [2k, 2k + 2) ms; the MOVE starts at 2 ms: steps 1..50 hold it
  EXPECT_EQ(ctrl0(1), 0.0);
  EXPECT_EQ(ctrl0(2), 1.0);
  EXPECT_EQ(ctrl0(51), 1.0);
  EXPECT_EQ(ctrl0(52), 0.0);
  EXPECT_EQ(ctrl0(200), 0.0);
}

TEST_F(SimTest, LeavingTheHeightBandEndsTheEpisodeWithFitnessZero) {
  const Robot robot = LoadBuiltin("quadruped");
  Episode episode(robot);
  SimulationDef sim;
  sim.duration = 10.0;
  FitnessDef fitness;
  fitness.height_band = 0.005;
  const EpisodeResult r = episode.Run(robot, DecodeText(testing::kCycleActuators), sim, fitness);
  EXPECT_EQ(r.end_reason, EndReason::kHeightBand);
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_LT(r.steps, 5000);
  fitness.function = FitnessFunction::kDistance;  // no height rule
  EXPECT_EQ(episode.Run(robot, DecodeText(testing::kCycleActuators), sim, fitness).end_reason, EndReason::kDuration);
}

TEST(Episode, BlowUpsEndWithAFlagNeverACrash) {
  InstallMujocoHandlers();
  SimulationDef sim;
  sim.duration = 2.0;
  RobotDef def;
  def.model = DataPath("unstable.xml");
  def.timestep = 0.01;
  const Robot unstable = Robot::Load(def);
  Episode e1(unstable);
  const EpisodeResult r1 = e1.Run(unstable, DecodeText("LOAD 0,127\nMOVE 1\n"), sim, FitnessDef{});
  EXPECT_EQ(r1.end_reason, EndReason::kMujocoWarning);
  EXPECT_EQ(r1.fitness, 0.0);
  EXPECT_LT(r1.steps, 200);
  def.model = DataPath("tiny_stack.xml");
  def.timestep = kDefaultTimestep;
  const Robot tiny = Robot::Load(def);
  // MuJoCo gave up while settling, so the unsettled pose is the start
  EXPECT_NE(tiny.settle().failure.find("MuJoCo"), std::string::npos) << tiny.settle().failure;
  EXPECT_TRUE(tiny.settle().warning());
  Episode e2(tiny);
  const EpisodeResult r2 = e2.Run(tiny, DecodeText("LOAD 0,127\nMOVE 1\n"), sim, FitnessDef{});
  EXPECT_EQ(r2.end_reason, EndReason::kMujocoError);
  EXPECT_EQ(r2.fitness, 0.0);
  // the data was reset after the error: the same episode again, and on a fresh mjData, agree
  const EpisodeResult again = e2.Run(tiny, DecodeText("LOAD 0,127\nMOVE 1\n"), sim, FitnessDef{});
  Episode fresh(tiny);
  const EpisodeResult first = fresh.Run(tiny, DecodeText("LOAD 0,127\nMOVE 1\n"), sim, FitnessDef{});
  EXPECT_EQ(again.end_reason, EndReason::kMujocoError);
  EXPECT_EQ(again.steps, r2.steps);
  EXPECT_EQ(first.steps, r2.steps);
  // and this thread's next episode of a sound robot runs to its end
  sim.duration = 0.5;
  RobotDef sound;
  sound.model = "hopper";
  sound.timestep = 0.01;
  const Robot hopper = Robot::Load(sound);
  Episode e3(hopper);
  const EpisodeResult sound_result = e3.Run(hopper, DecodeText("LOAD 0,127\nMOVE 1\n"), sim, FitnessDef{});
  EXPECT_NE(sound_result.end_reason, EndReason::kMujocoError);
  EXPECT_GT(sound_result.steps, 0);
  TakeMujocoWarning();
}

// SIGEL's timeout: an evaluation past its wall-clock budget stops with its own reason, scored 0
TEST_F(SimTest, AnEvaluationPastItsWallTimeEndsAsWallTime) {
  SimulationDef sim;
  sim.duration = 100.0;
  sim.max_wall_seconds = 1e-6;  // gone before the first check, at step 256
  const Robot robot = LoadBuiltin("quadruped");
  Episode episode(robot);
  const vm::DecodedProgram program =
      vm::Decode(vm::LoadProgramFile(std::string(SIGEL_SOURCE_DIR) + "/experiments/programs/oscillator.txt"), {});
  const EpisodeResult r = episode.Run(robot, program, sim, FitnessDef{});
  EXPECT_EQ(r.end_reason, EndReason::kWallTime);
  EXPECT_EQ(EndReasonName(r.end_reason), "wall_time");
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_EQ(r.steps, 255);
  sim.max_wall_seconds = 0.0;  // no limit: the same episode runs its course
  sim.duration = 1.0;
  EXPECT_EQ(episode.Run(robot, program, sim, FitnessDef{}).steps, 500);
}

// the step is the one the robot's model was loaded with: 0.1 s at 0.004 s is 25 steps
TEST(Episode, StepsAtTheTimestepTheRobotWasLoadedWith) {
  RobotDef def;
  def.model = "hopper";
  def.timestep = 0.004;
  const Robot robot = Robot::Load(def);
  EXPECT_DOUBLE_EQ(robot.model().opt.timestep, 0.004);
  Episode episode(robot);
  SimulationDef sim;
  sim.duration = 0.1;
  const EpisodeResult r = episode.Run(robot, DecodeText("MOVE 0\n"), sim, FitnessDef{});
  EXPECT_EQ(r.steps, 25);
  EXPECT_DOUBLE_EQ(r.simulated_seconds, 0.1);
}

TEST_F(SimTest, TrajectoryRecordsPosesAtItsFrameRate) {
  const Robot robot = LoadBuiltin("hopper");
  Episode episode(robot);
  Trajectory frames(robot, 25.0, false);
  SimulationDef sim;
  sim.duration = 2.0;
  episode.Run(robot, DecodeText(testing::kCycleActuators), sim, FitnessDef{}, &frames);
  EXPECT_EQ(frames.frames(), 51u);  // t = 0, 0.04, ..., 2.0
  EXPECT_EQ(frames.traced_steps(), 0u);
  EXPECT_EQ(frames.poses().size(), 51u * 2 * 7);
  EXPECT_DOUBLE_EQ(frames.poses()[2], robot.settle().torso_height);  // torso z of the (settled) start
  EXPECT_NEAR(frames.poses()[3], 1.0, 1e-9);                         // quaternion w
  // the joint positions of every frame: the free root's z is the torso's height (the poses are
  // mj_step's kinematics, one step behind its integrated qpos, except after the reset)
  const auto nq = static_cast<std::size_t>(robot.model().nq);
  ASSERT_EQ(frames.qpos().size(), 51u * nq);
  ASSERT_EQ(frames.frame_times().size(), 51u);
  EXPECT_NEAR(frames.frame_times()[50], 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(frames.qpos()[2], frames.poses()[2]);
  for (std::size_t f : {25u, 50u}) EXPECT_NEAR(frames.qpos()[f * nq + 2], frames.poses()[f * 2 * 7 + 2], 0.01) << f;
  EXPECT_TRUE(frames.mocap().empty());
}

}  // namespace
}  // namespace sigel::sim
