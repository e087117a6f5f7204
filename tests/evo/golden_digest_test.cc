// Pinned golden results (docs/development.md#tests-that-guard-the-semantics): small fixed
// evolutions on the quadruped, one per fitness function and one per tournament size, each with the
// digest of its final population written here as a constant. A change of semantics applied the
// same way everywhere (ties, selection, variation, fitness, the VM, the physics set-up) passes every
// determinism test but fails this one. Updating a constant is a decision that the commit message
// explains.
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/eval/serial_evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/program_text.h"

namespace sigel::evo {
namespace {

struct Golden {
  const char* name;
  sim::FitnessFunction fitness;
  int reproduction, mutation, crossover;
  const char* digest;
};

constexpr Golden kGolden[] = {
    {"nice_walking", sim::FitnessFunction::kNiceWalking, 20, 40, 40, "61672080ff530a63"},
    {"distance", sim::FitnessFunction::kDistance, 20, 40, 40, "947923cc5f2b16e4"},
    {"real_speed", sim::FitnessFunction::kRealSpeed, 20, 40, 40, "ff0d56267bfcf7ab"},
    {"force", sim::FitnessFunction::kForce, 20, 40, 40, "91400ed8c272c5da"},
    {"adaptive", sim::FitnessFunction::kAdaptive, 20, 40, 40, "eb102acbcd0a646e"},
    {"two_players_only", sim::FitnessFunction::kNiceWalking, 0, 1, 0, "b027b8340af7e2e6"},
    {"four_players_only", sim::FitnessFunction::kNiceWalking, 0, 0, 1, "9970f5baed31b4f6"},
};

void PrintTo(const Golden& g, std::ostream* os) { *os << g.name; }

class GoldenDigest : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenDigest, FinalPopulationIsPinned) {
  const Golden& g = GetParam();
  sim::RobotDef robot_def;
  robot_def.model = "quadruped";
  const sim::Robot robot = sim::Robot::Load(robot_def);
  eval::EvalSetup setup;
  setup.robot = &robot;
  setup.controller.language = vm::Language::AllInstructions();
  setup.simulation.duration = 2.0;
  setup.fitness.function = g.fitness;
  setup.fitness.height_band = 0.02;  // tight, so that nice_walking and force differ from distance
  EvolutionDef def;
  def.population = 8;
  def.tournaments_per_generation = 0.5;
  def.min_length = 10;
  def.max_length = 40;
  def.reproduction = g.reproduction;
  def.mutation = g.mutation;
  def.crossover = g.crossover;
  def.segment_swap = 0.25;
  // two slots start from the shipped oscillator, so that robots move, leave bands and fall
  const std::vector<vm::Program> seeds = {vm::LoadProgramFile(SIGEL_SOURCE_DIR "/experiments/programs/oscillator.txt")};
  Evolution evolution(def, setup.controller.language, RunSeed(2002, 0), seeds, 2);
  eval::SerialEvaluator evaluator(setup);
  evolution.EvaluatePopulation(evaluator);
  for (int generation = 1; generation <= 3; ++generation) evolution.RunGeneration(evaluator);
  // the digest pins fitness values only where there are some
  EXPECT_GT(evolution.Best().fitness, 0.0) << g.name;
  EXPECT_EQ(evolution.Digest(), g.digest) << g.name;
}

INSTANTIATE_TEST_SUITE_P(Runs, GoldenDigest, ::testing::ValuesIn(kGolden),
                         [](const ::testing::TestParamInfo<Golden>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace sigel::evo
