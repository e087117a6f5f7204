// Stopping a long run: the caller owns a StopSource (Ctrl-C in the CLI, a button in the
// dashboard) and hands its token to the engine, which stops at the next generation boundary
// with everything stored. RequestStop is a lock-free atomic store, safe in a signal handler.
#pragma once

#include <atomic>

namespace sigel::experiment {

class StopToken;

class StopSource {
 public:
  void RequestStop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  void Reset() noexcept { stop_.store(false, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return stop_.load(std::memory_order_relaxed); }
  StopToken token() const noexcept;

 private:
  static_assert(std::atomic<bool>::is_always_lock_free, "RequestStop must be safe in a signal handler");
  std::atomic<bool> stop_{false};
};

// a view of a StopSource; a default token never stops
class StopToken {
 public:
  StopToken() = default;
  bool stop_requested() const noexcept { return source_ != nullptr && source_->stop_requested(); }

 private:
  friend class StopSource;
  explicit StopToken(const StopSource* source) : source_(source) {}
  const StopSource* source_ = nullptr;
};

inline StopToken StopSource::token() const noexcept { return StopToken(this); }

}  // namespace sigel::experiment
