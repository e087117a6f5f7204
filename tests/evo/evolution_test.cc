// The determinism contract (docs/evolution.md#the-determinism-contract): the population after every
// generation, and the next draw of the master stream, are the same for any number of threads and
// any arrival order.
#include "sigel/evo/evolution.h"

#include <chrono>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/rng.h"
#include "sigel/eval/cached_evaluator.h"
#include "sigel/eval/serial_evaluator.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/sim/robot.h"
#include "tests/eval/shuffled_evaluator.h"

namespace sigel::evo {
namespace {

using testing::ShuffledEvaluator;

struct Outcome {
  std::vector<std::string> digests;  // after each generation
  std::uint64_t next_master_draw = 0;
  std::vector<GenerationStats> stats;
};

class EvolutionTest : public ::testing::Test {
 protected:
  EvolutionTest() : robot_(LoadRobot()) {
    setup_.robot = &robot_;
    setup_.controller.language = vm::Language::SigelWalking();
    setup_.simulation.duration = 0.4;
    def_.population = 16;
    def_.generations = 4;
    def_.tournaments_per_generation = 0.75;
    def_.min_length = 10;
    def_.max_length = 60;
    def_.reproduction = 20;
    def_.mutation = 40;
    def_.crossover = 40;
    def_.segment_swap = 0.3;
  }

  static sim::Robot LoadRobot() {
    sim::RobotDef def;
    def.model = "quadruped";
    return sim::Robot::Load(def);
  }

  Outcome Run(eval::Evaluator& evaluator) {
    Evolution evolution(def_, setup_.controller.language, RunSeed(1234, 0));
    Outcome out;
    out.stats.push_back(evolution.EvaluatePopulation(evaluator));
    out.digests.push_back(evolution.Digest());
    for (int g = 1; g <= def_.generations; ++g) {
      out.stats.push_back(evolution.RunGeneration(evaluator));
      out.digests.push_back(evolution.Digest());
    }
    Rng master = evolution.master();
    out.next_master_draw = master.Next();
    return out;
  }

  sim::Robot robot_;
  eval::EvalSetup setup_;
  EvolutionDef def_;
};

TEST_F(EvolutionTest, SameFinalPopulationForOneTwoAndFourThreadsAndShuffledResults) {
  eval::SerialEvaluator serial(setup_);
  const Outcome reference = Run(serial);
  for (int threads : {1, 2, 4}) {
    eval::ThreadEvaluator evaluator(setup_, threads);
    const Outcome o = Run(evaluator);
    EXPECT_EQ(o.digests, reference.digests) << threads << " threads";
    EXPECT_EQ(o.next_master_draw, reference.next_master_draw) << threads << " threads";
  }
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ShuffledEvaluator shuffled(setup_, seed);
    const Outcome o = Run(shuffled);
    EXPECT_EQ(o.digests, reference.digests) << "shuffle " << seed;
    EXPECT_EQ(o.next_master_draw, reference.next_master_draw) << "shuffle " << seed;
  }
  // the run did something: the population changed every generation
  for (std::size_t g = 1; g < reference.digests.size(); ++g) EXPECT_NE(reference.digests[g], reference.digests[g - 1]);
}

TEST_F(EvolutionTest, TheEvaluationCacheChangesNoBit) {
  // mostly mutation of short programs, so that repeats of a behaviour are common
  def_.generations = 6;
  def_.max_length = 20;
  def_.reproduction = 10;
  def_.mutation = 70;
  def_.crossover = 20;
  eval::SerialEvaluator serial(setup_);
  const Outcome reference = Run(serial);
  std::int64_t hits = -1;
  for (int threads : {1, 2, 4}) {
    eval::ThreadEvaluator evaluator(setup_, threads);
    eval::CachedEvaluator cached(evaluator, setup_.controller, 100000);
    const Outcome o = Run(cached);
    EXPECT_EQ(o.digests, reference.digests) << threads << " threads";
    EXPECT_EQ(o.next_master_draw, reference.next_master_draw) << threads << " threads";
    // every repeat of a behaviour is a hit, whatever the arrival order
    if (hits >= 0) {
      EXPECT_EQ(cached.hits(), hits) << threads << " threads";
    }
    hits = cached.hits();
  }
  EXPECT_GT(hits, 0);
  for (std::uint64_t seed : {1u, 2u}) {
    ShuffledEvaluator shuffled(setup_, seed);
    eval::CachedEvaluator cached(shuffled, setup_.controller, 100000);
    const Outcome o = Run(cached);
    EXPECT_EQ(o.digests, reference.digests) << "shuffle " << seed;
    EXPECT_EQ(cached.hits(), hits) << "shuffle " << seed;
  }
  // a tiny cache drops entries all the time, and still changes nothing
  eval::CachedEvaluator tiny(serial, setup_.controller, 3);
  EXPECT_EQ(Run(tiny).digests, reference.digests);
}

TEST_F(EvolutionTest, TheBestNeverGetsWorseAndOnlyChildrenAreEvaluated) {
  eval::SerialEvaluator serial(setup_);
  Evolution evolution(def_, setup_.controller.language, 99);
  const GenerationStats first = evolution.EvaluatePopulation(serial);
  EXPECT_EQ(first.evaluations, def_.population);
  double best = first.best;
  std::uint64_t next_id = evolution.next_id();
  for (int g = 1; g <= 6; ++g) {
    const GenerationStats s = evolution.RunGeneration(serial);
    EXPECT_GE(s.best, best);
    best = s.best;
    EXPECT_LE(s.worst, s.mean);
    EXPECT_LE(s.mean, s.best);
    // every child but a reproduced copy is evaluated once
    int children_evaluated = 0;
    for (const Individual& ind : evolution.population()) {
      EXPECT_TRUE(ind.evaluated);
      if (ind.generation == g && ind.origin != Origin::kReproduction) ++children_evaluated;
    }
    EXPECT_GE(s.evaluations, children_evaluated);  // some children were replaced again in the same generation
    EXPECT_LE(s.evaluations, static_cast<std::int64_t>(evolution.next_id() - next_id));
    next_id = evolution.next_id();
    EXPECT_GT(s.simulated_steps, 0);
  }
  EXPECT_EQ(evolution.generation(), 6);
}

TEST_F(EvolutionTest, ImportedProgramsFillTheFirstSlots) {
  std::vector<vm::Program> imported(2);
  imported[0].code = {{vm::Opcode::kLoad, 0, 100}, {vm::Opcode::kMove, 1, 0}};
  imported[1].code = {{vm::Opcode::kMove, 2, 0}};
  Evolution evolution(def_, setup_.controller.language, 5, imported, 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(evolution.population()[static_cast<std::size_t>(i)].program, imported[static_cast<std::size_t>(i % 2)]);
    EXPECT_EQ(evolution.population()[static_cast<std::size_t>(i)].origin, Origin::kImport);
  }
  EXPECT_EQ(evolution.population()[5].origin, Origin::kRandom);
  EXPECT_GE(evolution.population()[5].program.size(), 10u);
}

TEST(RunSeed, RunsGetDifferentStreams) {
  EXPECT_NE(RunSeed(1, 0), RunSeed(1, 1));
  EXPECT_NE(RunSeed(1, 0), RunSeed(2, 0));
  EXPECT_EQ(RunSeed(1, 3), RunSeed(1, 3));
}

}  // namespace
}  // namespace sigel::evo
