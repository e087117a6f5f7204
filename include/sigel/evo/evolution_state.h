// What a run of the evolution reports and resumes from, as plain data: the statistics of a
// generation and a checkpoint. Apart from evolution.h, which makes them, the store reads and
// writes them, so this header keeps to the standard library and plain-data headers (no
// simulator, no machine).
#pragma once

#include <cstdint>

#include "sigel/common/rng.h"
#include "sigel/evo/individual.h"

namespace sigel::evo {

struct GenerationStats {
  int generation = 0;
  double best = 0.0;
  double mean = 0.0;
  double worst = 0.0;
  std::int64_t evaluations = 0;  // results received, whether simulated or answered by a cache
  std::int64_t cache_hits = 0;   // of them, answered by the evaluation cache (set by its owner)
  std::int64_t simulated_steps = 0;
  double wall_seconds = 0.0;
  double busy_seconds = 0.0;  // of the calling thread outside Receive: scheduling, variation, bookkeeping
};

// everything a run needs to continue exactly where it stopped (a checkpoint)
struct EvolutionState {
  int generation = 0;
  Rng::State master{};
  std::uint64_t next_id = 1;
  Population population;
};

}  // namespace sigel::evo
