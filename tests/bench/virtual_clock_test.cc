// The scheduler simulator: a job waits for a free worker and results come back in the order the
// jobs end on the virtual clock; the real scheduler played on it does the same evolution
// whatever the number of workers, and keeps a lone worker busy all the time.
#include "bench/virtual_clock.h"

#include <cstdint>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/vm/program_text.h"

namespace sigel::bench {
namespace {

// job `id` takes lengths[id] seconds
JobModel Lengths(std::vector<double> lengths) {
  return [lengths = std::move(lengths)](std::uint64_t id, const Hash128&) {
    eval::EvalOutcome out;
    out.seconds = lengths[id];
    return out;
  };
}

vm::Program AProgram() { return vm::ParseProgram("LOAD 0,1\nMOVE 0\n"); }

TEST(VirtualClockTest, AJobWaitsForAFreeWorkerAndResultsComeInTheOrderJobsEnd) {
  VirtualClock clock(2, Lengths({3.0, 1.0, 1.0, 0.5}));
  for (std::uint64_t id = 0; id < 4; ++id) clock.Submit(id, AProgram());
  EXPECT_EQ(clock.workers(), 2);
  EXPECT_DOUBLE_EQ(clock.busy(), 4.0);  // jobs 0 and 1 started; 2 and 3 wait
  // 0 runs 0..3 and 1 runs 0..1; then 2 runs 1..2 and 3 runs 2..2.5 on the worker 1 freed
  const std::vector<std::pair<std::uint64_t, double>> expected = {{1, 1.0}, {2, 2.0}, {3, 2.5}, {0, 3.0}};
  for (const auto& [id, end] : expected) {
    EXPECT_EQ(clock.Receive().id, id);
    EXPECT_DOUBLE_EQ(clock.now(), end);
  }
  EXPECT_DOUBLE_EQ(clock.busy(), 5.5);
}

TEST(VirtualClockTest, JobsEndingTogetherComeBackLowestIdFirst) {
  VirtualClock clock(3, Lengths({1.0, 1.0, 1.0}));
  for (std::uint64_t id : {2u, 0u, 1u}) clock.Submit(id, AProgram());
  for (std::uint64_t id : {0u, 1u, 2u}) EXPECT_EQ(clock.Receive().id, id);
  EXPECT_DOUBLE_EQ(clock.now(), 1.0);
}

TEST(VirtualClockTest, TheModelSeesTheProgramsHashAndGivesTheResult) {
  Hash128 seen{};
  VirtualClock clock(1, [&seen](std::uint64_t id, const Hash128& program) {
    seen = program;
    return SyntheticJob(id, {0.25});
  });
  clock.Submit(7, AProgram());
  const eval::EvalOutcome out = clock.Receive();
  EXPECT_EQ(seen, ProgramHash(AProgram()));
  EXPECT_EQ(out.id, 7u);
  EXPECT_EQ(out.result.fitness, SyntheticJob(7, {0.25}).result.fitness);
  EXPECT_DOUBLE_EQ(clock.now(), 0.25);
}

class PlayVirtualTest : public ::testing::Test {
 protected:
  PlayVirtualTest() {
    def_.population = 12;
    def_.generations = 5;
    def_.min_length = 5;
    def_.max_length = 20;
  }
  VirtualPlay Play(int workers, bool side_by_side) const {
    return PlayVirtual(def_, controller_, 1, 2, workers, 0, side_by_side,
                       [](std::uint64_t id, const Hash128&) { return SyntheticJob(id, {1.0}); });
  }
  evo::EvolutionDef def_;
  vm::ControllerDef controller_;
};

TEST_F(PlayVirtualTest, ALoneWorkerIsNeverIdle) {
  for (const bool side_by_side : {false, true}) {
    const VirtualPlay play = Play(1, side_by_side);
    EXPECT_GT(play.evaluations, 2 * def_.population);
    EXPECT_DOUBLE_EQ(play.busy, static_cast<double>(play.evaluations));  // unit jobs
    EXPECT_DOUBLE_EQ(play.makespan, play.busy);
    EXPECT_EQ(play.generation_spans.size(), static_cast<std::size_t>(def_.generations));
  }
}

TEST_F(PlayVirtualTest, MoreWorkersShortenTheMakespanButNotTheEvolution) {
  const VirtualPlay one = Play(1, true);
  for (const bool side_by_side : {false, true}) {
    const VirtualPlay four = Play(4, side_by_side);
    EXPECT_EQ(four.evaluations, one.evaluations);
    EXPECT_DOUBLE_EQ(four.busy, one.busy);
    EXPECT_LT(four.makespan, one.makespan);
    EXPECT_GE(four.makespan, four.busy / 4);
  }
}

TEST_F(PlayVirtualTest, TheCriticalPathBoundsAGenerationBetweenOneAndAllItsEvaluations) {
  const CriticalPath path = PlayCriticalPath(def_, controller_);
  EXPECT_GE(path.evaluations, 1.0);
  EXPECT_GE(path.deepest, path.evaluations);
  EXPECT_LT(path.evaluations, path.evaluations_per_generation);
  EXPECT_LE(path.evaluations_per_generation, 2.0 * evo::TournamentsPerGeneration(def_));  // two children each
}

}  // namespace
}  // namespace sigel::bench
