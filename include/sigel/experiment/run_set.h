// Several runs played side by side on one shared evaluator. Each run's jobs get ids unique across
// the runs and its results are routed back to it through its own evaluation cache; while one run
// waits on its dependency schedule, the others' evaluations fill the workers. A run's state after
// each generation depends on the run alone, so every run ends exactly as it would played alone.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "sigel/eval/cached_evaluator.h"
#include "sigel/eval/evaluator.h"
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
  class Route;
  struct Lane {
    evo::Evolution* evolution = nullptr;
    int generations = 0;
    std::unique_ptr<Route> route;
    std::unique_ptr<eval::CachedEvaluator> cache;
    bool active = false;
  };

  void Submit(std::size_t lane, std::uint64_t id, const vm::Program& program);
  // hands a lane its ready results and plays on; returns false once the lane is done
  bool Advance(std::size_t lane, const Callbacks& callbacks);

  eval::Evaluator& shared_;
  std::vector<Lane> lanes_;
  std::uint64_t next_job_ = 1;
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::uint64_t>> jobs_;  // shared id -> lane, id
};

}  // namespace sigel::experiment
