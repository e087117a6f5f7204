// The MPI backend of the evaluator interface: rank 0 runs the evolution and hands evaluations
// out dynamically to the other ranks, each of which evaluates on its own threads. Messages
// carry only programs and results; every rank loads the robot and the experiment itself.
// Ranks must be alike (same byte order and double format): results travel as raw bytes.
// Callers go through MpiSession::Distribute (mpi_session.h), which exists without MPI too.
#pragma once

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "sigel/eval/episode_evaluation.h"
#include "sigel/eval/evaluator.h"
#include "sigel/eval/mpi_session.h"

namespace sigel::eval {

// --- rank 0 -------------------------------------------------------------------------

class MpiEvaluator final : public Evaluator {
 public:
  // waits for every other rank to say how many threads it evaluates on
  explicit MpiEvaluator(const MpiSession& session);
  ~MpiEvaluator() override;  // tells the other ranks to stop
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  void Submit(std::uint64_t id, const vm::Program& program) override;
  EvalOutcome Receive() override;
  int workers() const override { return total_capacity_; }

 private:
  void Dispatch();

  const MpiSession& session_;
  std::vector<int> capacity_;  // per rank: jobs it may hold (its threads + 1)
  std::vector<int> busy_;      // per rank: jobs out
  int total_capacity_ = 0;     // threads of all ranks
  std::deque<std::pair<std::uint64_t, std::vector<std::uint8_t>>> waiting_;  // not yet sent
};

// --- every other rank ------------------------------------------------------------

// evaluates what rank 0 sends, on `threads` threads, until rank 0 says stop
void ServeEvaluations(const MpiSession& session, const EvalSetup& setup, int threads);

}  // namespace sigel::eval
