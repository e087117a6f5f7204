// What the runs of one experiment reached: per generation the best and mean fitness across runs
// (mean ± standard error), per run its best fitness and when it was first reached, and what the
// runs cost. One computation for the dashboard's /stats route, `sigel report` and the Python
// module.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sigel/evo/evolution_state.h"

namespace sigel::store {
class Store;
}

namespace sigel::report {

struct MeanSe {
  double mean = 0.0;
  double se = 0.0;  // sample standard deviation / sqrt n; 0 for fewer than two values
};

// of no values: {0, 0}
MeanSe MeanAndSe(std::span<const double> values);

// one generation across the runs that reached it
struct GenerationBand {
  int generation = 0;
  std::size_t runs = 0;
  MeanSe best;
  MeanSe mean;
};

// a run's best fitness and the first generation that reached it
struct RunBest {
  int run = 0;  // its index among the summarised runs
  double best = 0.0;
  int reached = 0;
  int generations = 0;  // the last generation summarised
};

struct FitnessSummary {
  std::vector<GenerationBand> bands;  // by generation number, ascending
  std::vector<RunBest> runs;          // the runs with at least one generation
  MeanSe best;                        // over runs[].best
  double reached_mean = 0.0;          // mean of runs[].reached
  std::int64_t evaluations = 0, cache_hits = 0, simulated_steps = 0;
  double wall_seconds = 0.0;  // of the longest run: runs evolve side by side

  std::vector<double> BestPerRun() const;
};

// `per_run[r]` holds run r's generations in order
FitnessSummary Summarise(const std::vector<std::vector<evo::GenerationStats>>& per_run);

// every run of the store, in run order
std::vector<std::vector<evo::GenerationStats>> StatsPerRun(const store::Store& store);

// keeps a run's generations up to the first in which its evaluations, counted from its first
// generation, reach `budget`
void CutAtEvaluations(std::vector<evo::GenerationStats>& run, std::int64_t budget);

}  // namespace sigel::report
