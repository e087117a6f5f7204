// The local backend: every core by default, each result under the id it was submitted with,
// and a failure inside a worker reaches the caller instead of being lost.
#include "sigel/eval/thread_evaluator.h"

#include <map>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/eval/serial_evaluator.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/program_text.h"

namespace sigel::eval {
namespace {

class ThreadEvaluatorTest : public ::testing::Test {
 protected:
  ThreadEvaluatorTest() : robot_(Load()) {
    setup_.robot = &robot_;
    setup_.controller.language = vm::Language::AllInstructions();
    setup_.simulation.duration = 0.2;
    setup_.fitness.function = sim::FitnessFunction::kDistance;
  }
  static sim::Robot Load() {
    sim::RobotDef def;
    def.model = "hopper";
    return sim::Robot::Load(def);
  }
  sim::Robot robot_;
  EvalSetup setup_;
};

TEST_F(ThreadEvaluatorTest, UsesEveryCoreUnlessTold) {
  EXPECT_EQ(ThreadEvaluator(setup_, 0).workers(), ThreadEvaluator::DefaultThreads());
  EXPECT_EQ(ThreadEvaluator(setup_, -1).workers(), ThreadEvaluator::DefaultThreads());
  EXPECT_EQ(ThreadEvaluator(setup_, 3).workers(), 3);
  EXPECT_GE(ThreadEvaluator::DefaultThreads(), 1);
}

TEST_F(ThreadEvaluatorTest, EachResultComesBackUnderItsIdWithTheSerialValue) {
  std::map<std::uint64_t, vm::Program> programs;
  for (std::uint64_t id = 1; id <= 12; ++id) {
    programs[id] = vm::ParseProgram("LOAD 0," + std::to_string(40 * id) + "\nMOVE 0\nDELAY 5\nLOAD 0,-90\nMOVE 0\n");
  }
  SerialEvaluator serial(setup_);
  std::map<std::uint64_t, double> expected;
  for (const auto& [id, program] : programs) serial.Submit(id, program);
  for (std::size_t i = 0; i < programs.size(); ++i) {
    const EvalOutcome o = serial.Receive();
    expected[o.id] = o.result.fitness;
  }
  ThreadEvaluator threads(setup_, 3);
  for (const auto& [id, program] : programs) threads.Submit(id, program);
  std::map<std::uint64_t, double> got;
  for (std::size_t i = 0; i < programs.size(); ++i) {
    const EvalOutcome o = threads.Receive();
    EXPECT_EQ(got.count(o.id), 0u) << "id " << o.id << " twice";
    got[o.id] = o.result.fitness;
  }
  EXPECT_EQ(got, expected);
  EXPECT_FALSE(threads.TryReceive().has_value());
}

TEST_F(ThreadEvaluatorTest, AFailureInAWorkerReachesReceive) {
  EvalSetup narrow = setup_;
  narrow.controller.language = vm::Language::SigelWalking();  // no NOP
  ThreadEvaluator threads(narrow, 2);
  threads.Submit(1, vm::ParseProgram("NOP\n"));
  EXPECT_THROW(threads.Receive(), InputError);
}

}  // namespace
}  // namespace sigel::eval
