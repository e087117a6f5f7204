#include "sigel/report/fitness_summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace sigel::report {
namespace {

evo::GenerationStats Gen(int generation, double best, double mean, std::int64_t evaluations = 10) {
  evo::GenerationStats g;
  g.generation = generation;
  g.best = best;
  g.mean = mean;
  g.evaluations = evaluations;
  g.cache_hits = 1;
  g.simulated_steps = 100 * evaluations;
  g.wall_seconds = 0.5;
  return g;
}

TEST(FitnessSummary, MeanAndStandardError) {
  const std::vector<double> v{1.0, 2.0, 3.0, 6.0};
  const MeanSe m = MeanAndSe(v);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  // sample sd = sqrt(14 / 3); se = sd / 2
  EXPECT_NEAR(m.se, std::sqrt(14.0 / 3.0) / 2.0, 1e-12);
  const std::vector<double> one{4.0};
  EXPECT_DOUBLE_EQ(MeanAndSe(one).mean, 4.0);
  EXPECT_DOUBLE_EQ(MeanAndSe(one).se, 0.0);
  EXPECT_DOUBLE_EQ(MeanAndSe({}).mean, 0.0);
}

TEST(FitnessSummary, BandsAreKeyedByGenerationNumber) {
  // run 1 was resumed from generation 5, so its first generation is 5; run 2 has no generations
  const std::vector<std::vector<evo::GenerationStats>> runs{
      {Gen(0, 1.0, 0.5), Gen(1, 2.0, 1.0), Gen(5, 3.0, 1.5)}, {Gen(5, 5.0, 2.5), Gen(6, 4.0, 2.0)}, {}};
  const FitnessSummary s = Summarise(runs);
  ASSERT_EQ(s.bands.size(), 4u);
  EXPECT_EQ(s.bands[0].generation, 0);
  EXPECT_EQ(s.bands[0].runs, 1u);
  EXPECT_EQ(s.bands[2].generation, 5);
  EXPECT_EQ(s.bands[2].runs, 2u);
  EXPECT_DOUBLE_EQ(s.bands[2].best.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.bands[2].mean.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.bands[2].best.se, 1.0);  // sd of {3, 5} = sqrt 2, over sqrt 2
  EXPECT_EQ(s.bands[3].generation, 6);
}

TEST(FitnessSummary, BestPerRunAndWhenReached) {
  const std::vector<std::vector<evo::GenerationStats>> runs{{Gen(0, 1.0, 0.5), Gen(1, 3.0, 1.0), Gen(2, 3.0, 2.0)},
                                                            {Gen(0, 2.0, 1.0), Gen(1, 1.0, 0.5)},
                                                            {}};
  const FitnessSummary s = Summarise(runs);
  ASSERT_EQ(s.runs.size(), 2u);  // the empty run is left out
  EXPECT_EQ(s.runs[0].run, 0);
  EXPECT_DOUBLE_EQ(s.runs[0].best, 3.0);
  EXPECT_EQ(s.runs[0].reached, 1);  // the first generation at the best, not a later tie
  EXPECT_EQ(s.runs[0].generations, 2);
  EXPECT_DOUBLE_EQ(s.runs[1].best, 2.0);
  EXPECT_EQ(s.runs[1].reached, 0);
  EXPECT_DOUBLE_EQ(s.best.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.reached_mean, 0.5);
  EXPECT_EQ(s.BestPerRun(), (std::vector<double>{3.0, 2.0}));
  EXPECT_EQ(s.evaluations, 50);
  EXPECT_EQ(s.cache_hits, 5);
  EXPECT_EQ(s.simulated_steps, 5000);
  EXPECT_DOUBLE_EQ(s.wall_seconds, 1.5);  // the longest run; runs evolve side by side
}

TEST(FitnessSummary, CutAtEvaluationsKeepsTheGenerationThatReachesTheBudget) {
  std::vector<evo::GenerationStats> run{Gen(0, 1, 1, 10), Gen(1, 2, 1, 10), Gen(2, 3, 1, 10), Gen(3, 4, 1, 10)};
  CutAtEvaluations(run, 25);
  ASSERT_EQ(run.size(), 3u);
  EXPECT_EQ(run.back().generation, 2);
  CutAtEvaluations(run, 20);
  EXPECT_EQ(run.size(), 2u);
  CutAtEvaluations(run, 1000);  // a budget beyond the run keeps all of it
  EXPECT_EQ(run.size(), 2u);
}

}  // namespace
}  // namespace sigel::report
