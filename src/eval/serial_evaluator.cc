#include "sigel/eval/serial_evaluator.h"

#include <cassert>
#include <chrono>

namespace sigel::eval {

SerialEvaluator::SerialEvaluator(const EvalSetup& setup) : setup_(setup), episode_(*setup.robot) {}

void SerialEvaluator::Submit(std::uint64_t id, const vm::Program& program) { queue_.emplace_back(id, program); }

EvalOutcome SerialEvaluator::Receive() {
  assert(next_ < queue_.size() && "Receive without an outstanding job");
  const auto& [id, program] = queue_[next_++];
  const auto start = std::chrono::steady_clock::now();
  EvalOutcome out{id, Evaluate(setup_, episode_, program)};
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (next_ == queue_.size()) {
    queue_.clear();
    next_ = 0;
  }
  return out;
}

}  // namespace sigel::eval
