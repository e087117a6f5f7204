// How an experiment's progress reaches its caller: the engine calls an Observer from the thread
// that runs it, prints nothing itself, and a caller overrides only what it shows (the CLI's
// progress bar, the dashboard's live updates, a test's recorder).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sigel/evo/evolution.h"
#include "sigel/store/store.h"

namespace sigel::sim {
struct EpisodeResult;
}

namespace sigel::experiment {

struct ExperimentStart {
  std::string name;
  std::string dir;    // the output folder
  std::string robot;  // the robot's name
  int runs = 0;
  int generations = 0;  // per run
  int population = 0;
  double duration = 0.0;  // simulated seconds per evaluation
  int workers = 0;
  int remaining_generations = 0;  // over every unfinished run
  // how the robot's start state came about (sim::DescribeSettle), when it was loaded here
  std::string start;
  bool start_warning = false;  // it did not come to rest
};

struct ExperimentSummary {
  bool stopped = false;  // by the stop token, before every run finished
  int stopped_run = -1;  // where it stopped (when stopped)
  int stopped_generation = -1;
  std::vector<store::RunRecord> runs;  // every run, as stored at the end
  std::int64_t evaluations = 0;        // in this call
  std::int64_t cache_hits = 0;         // of them, answered by the evaluation cache
  double wall_seconds = 0.0;           // of this call
  double busy_seconds = 0.0;           // of the generations' scheduling, variation and bookkeeping
};

// Runs play side by side: the calls of different runs interleave, each run's in its own order
// (started, its evaluations and generations, finished).
class Observer {
 public:
  virtual ~Observer() = default;

  virtual void ExperimentStarted(const ExperimentStart& /*start*/) {}
  // `from_generation`: the checkpoint it continues from, -1 for a new run
  virtual void RunStarted(int /*run*/, int /*from_generation*/) {}
  virtual void EvaluationDone(int /*run*/, std::uint64_t /*id*/, const sim::EpisodeResult& /*result*/) {}
  // after the generation is stored
  virtual void GenerationDone(int /*run*/, const evo::GenerationStats& /*stats*/) {}
  virtual void RunFinished(const store::RunRecord& /*run*/) {}
  virtual void ExperimentFinished(const ExperimentSummary& /*summary*/) {}
};

}  // namespace sigel::experiment
