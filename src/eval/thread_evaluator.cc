#include "sigel/eval/thread_evaluator.h"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel::eval {

namespace {

// ThreadSanitizer cannot see oneTBB's own synchronisation (Debian's libtbb is not instrumented),
// so a job's hand-over to a worker would look like a race. Under it, and only there, a mutex
// held while a job is enqueued and taken by the worker before it reads the job makes the
// hand-over visible (a lock per job of milliseconds).
#if defined(__SANITIZE_THREAD__)
std::mutex handover;
struct Handover {
  std::lock_guard<std::mutex> lock{handover};
};
#else
struct Handover {};
#endif

}  // namespace

struct ThreadEvaluator::Impl {
  Impl(int threads)
      // the limit counts the calling thread too, which never works here
      : control(tbb::global_control::max_allowed_parallelism,
                static_cast<std::size_t>(std::max(threads + 1, tbb::info::default_concurrency()))),
        // no slot reserved for the calling thread: it only waits in Receive
        arena(threads, 0) {}

  tbb::global_control control;
  tbb::task_arena arena;
  tbb::enumerable_thread_specific<std::unique_ptr<sim::Episode>> episodes;

  std::mutex mutex;
  std::condition_variable changed;  // a job finished
  std::deque<EvalOutcome> done;
  std::exception_ptr failure;
  std::size_t running = 0;  // submitted and not yet finished
  // the programs of the jobs not yet taken, by id: a job's task captures no heap memory, so that
  // nothing of it is left once `running` says it is done (oneTBB frees the task itself a moment
  // later, which LeakSanitizer saw as a leak when the process ended in between)
  std::unordered_map<std::uint64_t, vm::Program> programs;
};

void CheckThreads(int threads) {
  if (threads > kMaxThreads) {
    throw InputError(fmt::format("threads {}: at most {} worker threads (0: every core)", threads, kMaxThreads));
  }
}

int ThreadEvaluator::DefaultThreads() { return tbb::info::default_concurrency(); }

// checked before the arena exists
int ThreadEvaluator::Workers(int threads) {
  CheckThreads(threads);
  return threads > 0 ? threads : DefaultThreads();
}

ThreadEvaluator::ThreadEvaluator(const EvalSetup& setup, int threads)
    : setup_(setup), threads_(Workers(threads)), impl_(std::make_unique<Impl>(threads_)) {}

ThreadEvaluator::~ThreadEvaluator() {
  // jobs still running refer to this object
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->changed.wait(lock, [this] { return impl_->running == 0; });
}

void ThreadEvaluator::Submit(std::uint64_t id, const vm::Program& program) {
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    ++impl_->running;
    impl_->programs.insert_or_assign(id, program);
  }
  // enqueue never blocks the caller: it keeps scheduling while the workers evaluate
  [[maybe_unused]] const Handover enqueued;
  impl_->arena.enqueue([this, id] {
    { [[maybe_unused]] const Handover taken; }
    std::optional<EvalOutcome> outcome;
    std::exception_ptr failure;
    try {
      vm::Program taken;
      {
        const std::lock_guard<std::mutex> lock(impl_->mutex);
        auto job = impl_->programs.extract(id);
        assert(!job.empty());  // ids of jobs in flight are unique (the evaluator's contract)
        taken = std::move(job.mapped());
      }
      std::unique_ptr<sim::Episode>& episode = impl_->episodes.local();
      if (!episode) episode = std::make_unique<sim::Episode>(*setup_.robot);
      const auto start = std::chrono::steady_clock::now();
      outcome = EvalOutcome{id, Evaluate(setup_, *episode, taken)};
      outcome->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    if (outcome) impl_->done.push_back(*outcome);
    if (failure && !impl_->failure) impl_->failure = failure;
    --impl_->running;
    impl_->changed.notify_all();
  });
}

EvalOutcome ThreadEvaluator::Receive() {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->changed.wait(lock, [this] { return !impl_->done.empty() || impl_->failure; });
  if (impl_->failure) std::rethrow_exception(impl_->failure);
  EvalOutcome out = impl_->done.front();
  impl_->done.pop_front();
  return out;
}

std::optional<EvalOutcome> ThreadEvaluator::TryReceive() {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->failure) std::rethrow_exception(impl_->failure);
  if (impl_->done.empty()) return std::nullopt;
  EvalOutcome out = impl_->done.front();
  impl_->done.pop_front();
  return out;
}

}  // namespace sigel::eval
