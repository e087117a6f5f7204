// A test backend whose results arrive in an order that has nothing to do with submission: it
// evaluates a random one of the outstanding jobs after a random short delay.
#pragma once

#include <chrono>
#include <thread>
#include <utility>
#include <vector>

#include "sigel/common/rng.h"
#include "sigel/eval/episode_evaluation.h"
#include "sigel/eval/evaluator.h"

namespace sigel::testing {

class ShuffledEvaluator final : public eval::Evaluator {
 public:
  ShuffledEvaluator(const eval::EvalSetup& setup, std::uint64_t seed)
      : setup_(setup), episode_(*setup.robot), rng_(seed) {}
  void Submit(std::uint64_t id, const vm::Program& program) override { pending_.emplace_back(id, program); }
  eval::EvalOutcome Receive() override {
    const std::size_t pick = rng_.Below(pending_.size());
    std::swap(pending_[pick], pending_.back());
    auto [id, program] = std::move(pending_.back());
    pending_.pop_back();
    std::this_thread::sleep_for(std::chrono::microseconds(rng_.Below(300)));
    return {id, eval::Evaluate(setup_, episode_, program)};
  }
  int workers() const override { return 1; }

 private:
  eval::EvalSetup setup_;
  sim::Episode episode_;
  Rng rng_;
  std::vector<std::pair<std::uint64_t, vm::Program>> pending_;
};

}  // namespace sigel::testing
