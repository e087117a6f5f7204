// The one interface between evolution and the machines that evaluate: submit (job id, program),
// receive (job id, result) in any order. Backends: threads (thread_evaluator.h), MPI ranks
// (mpi_evaluator.h); the evaluation cache (cached_evaluator.h) sits in front of either.
#pragma once

#include <cstdint>

#include "sigel/sim/episode.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/program.h"

namespace sigel::eval {

// --- what every evaluation shares (read-only) --------------------------------

struct EvalSetup {
  const sim::Robot* robot = nullptr;
  vm::ControllerDef controller;
  sim::SimulationDef simulation;
  sim::FitnessDef fitness;
};

// one evaluation on a worker's episode: decode, run. A pure function of (setup, program).
sim::EpisodeResult Evaluate(const EvalSetup& setup, sim::Episode& episode, const vm::Program& program);

// --- the interface ----------------------------------------------------------

struct EvalOutcome {
  std::uint64_t id = 0;
  sim::EpisodeResult result;
  double seconds = 0.0;  // wall time on the worker (local backends; 0 from MPI and for a cache hit)
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;

  virtual void Submit(std::uint64_t id, const vm::Program& program) = 0;
  // blocks until one submitted evaluation has finished; at least one must be outstanding
  virtual EvalOutcome Receive() = 0;
  // how many evaluations can run at once
  virtual int workers() const = 0;
};

// evaluates in the caller's thread, one job per Receive, in submission order
class SerialEvaluator final : public Evaluator {
 public:
  explicit SerialEvaluator(const EvalSetup& setup);
  void Submit(std::uint64_t id, const vm::Program& program) override;
  EvalOutcome Receive() override;
  int workers() const override { return 1; }

 private:
  EvalSetup setup_;
  sim::Episode episode_;
  std::vector<std::pair<std::uint64_t, vm::Program>> queue_;
  std::size_t next_ = 0;
};

}  // namespace sigel::eval
