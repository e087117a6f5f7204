// httplib's request workers, where an event stream does not keep one. httplib runs a chunked
// response (the event stream) on the worker that took its request, for as long as it lasts;
// with a fixed pool, 32 open streams left no worker for any other request. Here a worker whose
// request turns into a stream calls Detach: a fresh worker takes its place at once, and the
// detached thread serves its connection to the end and then stops. The caller bounds how many
// streams there are; the pool of request workers never shrinks.
#pragma once

#include <httplib.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>

namespace sigel::server {

class RequestPool final : public httplib::TaskQueue {
 public:
  explicit RequestPool(std::size_t workers) : state_(std::make_shared<State>()) {
    for (std::size_t i = 0; i < workers; ++i) Spawn(state_);
  }
  ~RequestPool() override { shutdown(); }
  RequestPool(const RequestPool&) = delete;
  RequestPool& operator=(const RequestPool&) = delete;

  void enqueue(std::function<void()> job) override {
    {
      const std::lock_guard lock(state_->mutex);
      state_->jobs.push_back(std::move(job));
    }
    state_->ready.notify_one();
  }

  // the queued jobs run, then every thread ends, detached ones when their connections do
  void shutdown() override {
    std::unique_lock lock(state_->mutex);
    state_->stopping = true;
    state_->ready.notify_all();
    state_->ended.wait(lock, [this] { return state_->threads == 0; });
  }

  // on a worker of a pool: a fresh worker replaces this thread, which stops after its job;
  // false off a worker, after shutdown, or when no thread can be started
  static bool Detach() {
    const std::shared_ptr<State> state = current_;
    if (!state || detached_) return false;
    {
      const std::lock_guard lock(state->mutex);
      if (state->stopping) return false;
    }
    if (!Spawn(state)) return false;
    detached_ = true;
    return true;
  }

  // threads alive now: the workers and the detached ones
  std::size_t threads() const {
    const std::lock_guard lock(state_->mutex);
    return state_->threads;
  }

 private:
  // shared with every thread, so that a detached one outlives nothing it uses
  struct State {
    std::mutex mutex;
    std::condition_variable ready;  // a job, or stopping
    std::condition_variable ended;  // a thread ended
    std::deque<std::function<void()>> jobs;
    std::size_t threads = 0;
    bool stopping = false;
  };

  static bool Spawn(const std::shared_ptr<State>& state) {
    {
      const std::lock_guard lock(state->mutex);
      ++state->threads;
    }
    try {
      std::thread(Work, state).detach();
      return true;
    } catch (const std::system_error&) {
      const std::lock_guard lock(state->mutex);
      --state->threads;
      state->ended.notify_all();
      return false;
    }
  }

  static void Work(std::shared_ptr<State> state) {
    current_ = state;
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock lock(state->mutex);
        state->ready.wait(lock, [&] { return !state->jobs.empty() || state->stopping; });
        if (state->jobs.empty()) break;
        job = std::move(state->jobs.front());
        state->jobs.pop_front();
      }
      try {
        job();
      } catch (...) {
        // httplib answers a handler's exception itself; anything past it ends one connection only
      }
      if (detached_) break;
    }
    current_.reset();
    const std::lock_guard lock(state->mutex);
    --state->threads;
    state->ended.notify_all();
  }

  static inline thread_local std::shared_ptr<State> current_;
  static inline thread_local bool detached_ = false;
  std::shared_ptr<State> state_;
};

}  // namespace sigel::server
