// The smallest backend: evaluates in the caller's thread, one job per Receive, in submission
// order (the reference the other backends are tested against).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "sigel/eval/episode_evaluation.h"
#include "sigel/eval/evaluator.h"

namespace sigel::eval {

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
