// The local backend: evaluations run on a oneTBB arena of worker threads, each with its own
// Episode (mjData + VM) on the shared read-only robot; results come back as they finish.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>

#include "sigel/eval/episode_evaluation.h"
#include "sigel/eval/evaluator.h"

namespace sigel::eval {

// the most worker threads one evaluator starts: every front end (sigel run's --threads, the
// dashboard's start) takes 1..kMaxThreads, or 0 for every core
inline constexpr int kMaxThreads = 1024;
// throws InputError naming `threads` above kMaxThreads (a count the system cannot start would
// abort in pthread_create or TBB rather than fail)
void CheckThreads(int threads);

class ThreadEvaluator final : public Evaluator {
 public:
  // threads <= 0: every core; above kMaxThreads: InputError (CheckThreads)
  ThreadEvaluator(const EvalSetup& setup, int threads);
  ~ThreadEvaluator() override;
  ThreadEvaluator(const ThreadEvaluator&) = delete;
  ThreadEvaluator& operator=(const ThreadEvaluator&) = delete;

  void Submit(std::uint64_t id, const vm::Program& program) override;
  EvalOutcome Receive() override;
  // a finished result if there is one, without waiting
  std::optional<EvalOutcome> TryReceive() override;
  int workers() const override { return threads_; }

  // the number of cores oneTBB sees
  static int DefaultThreads();

 private:
  struct Impl;
  static int Workers(int threads);
  EvalSetup setup_;
  int threads_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sigel::eval
