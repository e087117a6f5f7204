// Several runs played side by side on one shared evaluator. Each run is a client of the shared
// evaluator (eval/shared_evaluator.h) through its own evaluation cache, so it sees the one
// evaluator interface with ids of its own; while one run waits on its dependency schedule, the
// others' evaluations fill the workers. A run's state after each generation depends on the run
// alone, so every run ends exactly as it would played alone.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "sigel/eval/cached_evaluator.h"
#include "sigel/eval/evaluator.h"
#include "sigel/eval/shared_evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/vm/controller_def.h"

namespace sigel::experiment {

class RunSet {
 public:
  struct Callbacks {
    // before a lane plays its first step; false: do not start it (and no later lane)
    std::function<bool(std::size_t lane)> start;
    // every result of a lane, cached or simulated, before the lane sees it
    std::function<void(std::size_t lane, const eval::EvalOutcome& outcome)> evaluation;
    // after each step of a lane (generation 0 or a generation); false: the lane stops there
    std::function<bool(std::size_t lane, const evo::GenerationStats& stats)> generation;
  };

  // `shared`: built by the caller (threads, MPI or any other backend)
  explicit RunSet(eval::Evaluator& shared);
  ~RunSet();
  RunSet(const RunSet&) = delete;
  RunSet& operator=(const RunSet&) = delete;

  // a run to play up to `generations`; its evaluations go through a cache of `cache_entries`
  std::size_t Add(evo::Evolution& evolution, int generations, const vm::ControllerDef& controller,
                  std::size_t cache_entries);
  eval::CachedEvaluator& cache(std::size_t lane) { return *lanes_[lane].cache; }

  // plays until every lane has reached its generations or was stopped; at most `concurrent`
  // lanes at once (0: all), started in the order they were added
  void Play(const Callbacks& callbacks, std::size_t concurrent = 0);

 private:
  struct Lane {
    evo::Evolution* evolution = nullptr;
    int generations = 0;
    std::unique_ptr<eval::CachedEvaluator> cache;  // over the lane's client of `shared_`
    bool active = false;
  };

  // hands a lane the results at hand and plays on; returns false once the lane is done
  bool Advance(std::size_t lane, const Callbacks& callbacks);

  eval::SharedEvaluator shared_;
  std::vector<Lane> lanes_;
};

}  // namespace sigel::experiment
