// Runs side by side: every run of a set, played interleaved on one evaluator (1, 2, 4 threads,
// shuffled arrival, with and without the cache), passes through exactly the states it passes
// through played alone, one after another.
#include "sigel/experiment/run_set.h"

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/eval/serial_evaluator.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/sim/robot.h"
#include "tests/eval/shuffled_evaluator.h"

namespace sigel::experiment {
namespace {

constexpr int kRuns = 3;
constexpr int kGenerations = 4;

class RunSetTest : public ::testing::Test {
 protected:
  RunSetTest() : robot_(Load()) {
    setup_.robot = &robot_;
    setup_.controller.language = vm::Language::SigelWalking();
    setup_.simulation.duration = 0.2;
    def_.population = 10;
    def_.tournaments_per_generation = 0.8;
    def_.min_length = 10;
    def_.max_length = 50;
    def_.reproduction = 20;
    def_.mutation = 40;
    def_.crossover = 40;
  }
  static sim::Robot Load() {
    sim::RobotDef def;
    def.model = "quadruped";
    return sim::Robot::Load(def);
  }

  // per run: the digest after each of its steps
  using Trace = std::vector<std::vector<std::string>>;

  Trace Alone() {
    Trace trace(kRuns);
    eval::SerialEvaluator serial(setup_);
    for (int r = 0; r < kRuns; ++r) {
      evo::Evolution evolution(def_, setup_.controller.language, evo::RunSeed(8, r));
      evolution.EvaluatePopulation(serial);
      trace[static_cast<std::size_t>(r)].push_back(evolution.Digest());
      for (int g = 1; g <= kGenerations; ++g) {
        evolution.RunGeneration(serial);
        trace[static_cast<std::size_t>(r)].push_back(evolution.Digest());
      }
    }
    return trace;
  }

  Trace Together(eval::Evaluator& shared, std::size_t cache_entries, std::size_t concurrent,
                 std::vector<std::size_t>* order = nullptr) {
    std::vector<std::unique_ptr<evo::Evolution>> runs;
    RunSet set(shared);
    for (int r = 0; r < kRuns; ++r) {
      runs.push_back(std::make_unique<evo::Evolution>(def_, setup_.controller.language, evo::RunSeed(8, r)));
      set.Add(*runs.back(), kGenerations, setup_.controller, cache_entries);
    }
    Trace trace(kRuns);
    RunSet::Callbacks callbacks;
    callbacks.generation = [&](std::size_t lane, const evo::GenerationStats& /*stats*/) {
      trace[lane].push_back(runs[lane]->Digest());
      if (order != nullptr) order->push_back(lane);
      return true;
    };
    set.Play(callbacks, concurrent);
    return trace;
  }

  sim::Robot robot_;
  eval::EvalSetup setup_;
  evo::EvolutionDef def_;
};

TEST_F(RunSetTest, InterleavedRunsEndExactlyAsRunsPlayedAlone) {
  const Trace alone = Alone();
  for (int threads : {1, 2, 4}) {
    eval::ThreadEvaluator evaluator(setup_, threads);
    EXPECT_EQ(Together(evaluator, 0, 0), alone) << threads << " threads";
    if (threads != 2) continue;
    EXPECT_EQ(Together(evaluator, 100000, 0), alone) << threads << " threads, cache";
    // one after another through the same code
    EXPECT_EQ(Together(evaluator, 100000, 1), alone) << threads << " threads, sequential";
  }
  for (std::uint64_t seed : {4u, 5u}) {
    testing::ShuffledEvaluator shuffled(setup_, seed);
    std::vector<std::size_t> order;
    EXPECT_EQ(Together(shuffled, 100000, 0, &order), alone) << "shuffle " << seed;
    // the runs did interleave: some generation of a later run ends before the first run's last
    const auto last_of_first = std::find(order.rbegin(), order.rend(), 0u);
    const bool interleaved = std::any_of(last_of_first, order.rend(), [](std::size_t lane) { return lane != 0; });
    EXPECT_TRUE(interleaved) << "shuffle " << seed;
  }
  for (const auto& run : alone) EXPECT_EQ(run.size(), static_cast<std::size_t>(kGenerations + 1));
}

TEST_F(RunSetTest, ALaneStopsWhereItsCallbackSaysAndLaterLanesDoNotStart) {
  eval::ThreadEvaluator evaluator(setup_, 2);
  std::vector<std::unique_ptr<evo::Evolution>> runs;
  RunSet set(evaluator);
  for (int r = 0; r < kRuns; ++r) {
    runs.push_back(std::make_unique<evo::Evolution>(def_, setup_.controller.language, evo::RunSeed(8, r)));
    set.Add(*runs.back(), kGenerations, setup_.controller, 1000);
  }
  std::vector<std::size_t> started;
  RunSet::Callbacks callbacks;
  callbacks.start = [&](std::size_t lane) {
    if (lane == 2) return false;
    started.push_back(lane);
    return true;
  };
  callbacks.generation = [&](std::size_t lane, const evo::GenerationStats& s) { return lane != 1 || s.generation < 2; };
  set.Play(callbacks, 0);
  EXPECT_EQ(started, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(runs[0]->generation(), kGenerations);
  EXPECT_EQ(runs[1]->generation(), 2);
  EXPECT_EQ(runs[2]->generation(), 0);
  EXPECT_FALSE(runs[2]->population()[0].evaluated);
}

}  // namespace
}  // namespace sigel::experiment
