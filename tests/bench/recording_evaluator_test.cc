// The check's recording backend: every result and wall time is kept by program, and replayed on
// the virtual clock as the program's result and mean time; a program it never saw is counted.
#include "bench/recording_evaluator.h"

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/sim/robot.h"
#include "sigel/vm/program_text.h"

namespace sigel::bench {
namespace {

class RecordingEvaluatorTest : public ::testing::Test {
 protected:
  RecordingEvaluatorTest() : robot_(Load()) {
    setup_.robot = &robot_;
    setup_.controller.language = vm::Language::AllInstructions();
    setup_.simulation.duration = 0.2;
  }
  static sim::Robot Load() {
    sim::RobotDef def;
    def.model = "hopper";
    return sim::Robot::Load(def);
  }
  static vm::Program Swing(int target) {
    return vm::ParseProgram("LOAD 0," + std::to_string(target) + "\nMOVE 0\nDELAY 5\nLOAD 0,-90\nMOVE 0\n");
  }
  sim::Robot robot_;
  eval::EvalSetup setup_;
};

TEST_F(RecordingEvaluatorTest, KeepsEachProgramsResultAndTimeAndReplaysThem) {
  const std::vector<vm::Program> programs = {Swing(40), Swing(120), Swing(40)};  // the first twice
  RecordingEvaluator recording(setup_, 2);
  EXPECT_EQ(recording.workers(), 2);
  for (std::uint64_t id = 0; id < programs.size(); ++id) recording.Submit(id, programs[id]);
  for (std::size_t i = 0; i < programs.size(); ++i) recording.Receive();
  ASSERT_EQ(recording.seen().size(), 2u);
  const RecordingEvaluator::Seen& twice = recording.seen().at(ProgramHash(programs[0]));
  EXPECT_EQ(twice.count, 2);
  EXPECT_GT(twice.seconds, 0.0);
  EXPECT_EQ(recording.seen().at(ProgramHash(programs[1])).count, 1);

  sim::Episode episode(robot_);
  const sim::EpisodeResult direct = eval::Evaluate(setup_, episode, programs[0]);
  int unknown = 0;
  const JobModel replay = recording.Replay(unknown);
  const eval::EvalOutcome replayed = replay(5, ProgramHash(programs[0]));
  EXPECT_EQ(replayed.result.fitness, direct.fitness);
  EXPECT_EQ(replayed.result.steps, direct.steps);
  EXPECT_DOUBLE_EQ(replayed.seconds, twice.seconds / 2);
  EXPECT_EQ(unknown, 0);

  const eval::EvalOutcome never = replay(6, ProgramHash(Swing(7)));
  EXPECT_EQ(unknown, 1);
  EXPECT_EQ(never.seconds, 0.0);
}

}  // namespace
}  // namespace sigel::bench
