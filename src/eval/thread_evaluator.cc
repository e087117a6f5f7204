#include "sigel/eval/thread_evaluator.h"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace sigel::eval {

struct ThreadEvaluator::Impl {
  Impl(int threads)
      : control(tbb::global_control::max_allowed_parallelism,
                static_cast<std::size_t>(std::max(threads, tbb::info::default_concurrency()))),
        // no slot reserved for the calling thread: it only waits in Receive
        arena(threads, 0) {}

  tbb::global_control control;
  tbb::task_arena arena;
  tbb::task_group group;
  tbb::enumerable_thread_specific<std::unique_ptr<sim::Episode>> episodes;

  std::mutex mutex;
  std::condition_variable ready;
  std::deque<EvalOutcome> done;
  std::exception_ptr failure;
};

int ThreadEvaluator::DefaultThreads() { return tbb::info::default_concurrency(); }

ThreadEvaluator::ThreadEvaluator(const EvalSetup& setup, int threads)
    : setup_(setup), threads_(threads > 0 ? threads : DefaultThreads()), impl_(std::make_unique<Impl>(threads_)) {}

ThreadEvaluator::~ThreadEvaluator() {
  impl_->arena.execute([this] { impl_->group.wait(); });
}

void ThreadEvaluator::Submit(std::uint64_t id, const vm::Program& program) {
  impl_->arena.execute([this, id, program] {
    impl_->group.run([this, id, program] {
      try {
        std::unique_ptr<sim::Episode>& episode = impl_->episodes.local();
        if (!episode) episode = std::make_unique<sim::Episode>(*setup_.robot);
        EvalOutcome outcome{id, Evaluate(setup_, *episode, program)};
        const std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->done.push_back(outcome);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(impl_->mutex);
        if (!impl_->failure) impl_->failure = std::current_exception();
      }
      impl_->ready.notify_one();
    });
  });
}

EvalOutcome ThreadEvaluator::Receive() {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->ready.wait(lock, [this] { return !impl_->done.empty() || impl_->failure; });
  if (impl_->failure) std::rethrow_exception(impl_->failure);
  EvalOutcome out = impl_->done.front();
  impl_->done.pop_front();
  return out;
}

}  // namespace sigel::eval
