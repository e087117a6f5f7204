// The one interface between evolution and the machines that evaluate: submit (job id, program),
// receive (job id, result) in any order. It carries programs and plain results only, so that a
// caller (the evolution, the engine) compiles against no physics; the episode that computes a
// result is the backends' business (episode_evaluation.h).
//
// Backends: serial (serial_evaluator.h), threads (thread_evaluator.h), MPI ranks
// (mpi_evaluator.h). Evaluators over an evaluator: the evaluation cache (cached_evaluator.h) and
// one evaluator shared by several runs (shared_evaluator.h).
#pragma once

#include <cstdint>
#include <optional>

#include "sigel/sim/episode_result.h"
#include "sigel/vm/program.h"

namespace sigel::eval {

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
  // a finished evaluation if one is at hand, without waiting; a backend that cannot tell says
  // none, and its results come through Receive
  virtual std::optional<EvalOutcome> TryReceive() { return std::nullopt; }
  // how many evaluations can run at once
  virtual int workers() const = 0;
};

}  // namespace sigel::eval
