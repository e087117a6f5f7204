#include "sigel/eval/cached_evaluator.h"

#include <cassert>
#include <cstdint>
#include <utility>

#include "sigel/common/error.h"
#include "sigel/vm/effective_code.h"

namespace sigel::eval {

CachedEvaluator::CachedEvaluator(Evaluator& inner, const vm::ControllerDef& controller, std::size_t capacity)
    : inner_(inner), controller_(controller), capacity_(capacity) {}

void CachedEvaluator::Submit(std::uint64_t id, const vm::Program& program) {
  if (capacity_ == 0) {
    inner_.Submit(id, program);
    return;
  }
  Hash128 key;
  try {
    key = vm::BehaviourKey(program, controller_);
  } catch (const InputError&) {
    inner_.Submit(id, program);  // a program the controller rejects: the evaluation reports it
    return;
  }
  if (const auto hit = index_.find(key); hit != index_.end()) {
    entries_.splice(entries_.begin(), entries_, hit->second);
    Answer(id, hit->second->second);
    return;
  }
  if (const auto same = waiting_.find(key); same != waiting_.end()) {
    same->second.push_back(id);
    return;
  }
  waiting_[key];
  running_[id] = key;
  inner_.Submit(id, program);
}

EvalOutcome CachedEvaluator::Receive() {
  if (ready_.empty()) Accept(inner_.Receive());
  return Pop();
}

std::optional<EvalOutcome> CachedEvaluator::TryReceive() {
  if (ready_.empty()) {
    std::optional<EvalOutcome> outcome = inner_.TryReceive();
    if (!outcome) return std::nullopt;
    Accept(*outcome);
  }
  return Pop();
}

EvalOutcome CachedEvaluator::Pop() {
  EvalOutcome out = ready_.front();
  ready_.pop_front();
  return out;
}

void CachedEvaluator::Accept(const EvalOutcome& outcome) {
  ready_.push_back(outcome);
  const auto it = running_.find(outcome.id);
  if (it == running_.end()) return;  // not cached (rejected program or no cache)
  const Hash128 key = it->second;
  running_.erase(it);
  Store(key, outcome.result);
  const auto waiters = waiting_.find(key);
  assert(waiters != waiting_.end());
  for (std::uint64_t id : waiters->second) Answer(id, outcome.result);
  waiting_.erase(waiters);
}

void CachedEvaluator::Remember(const vm::Program& program, const sim::EpisodeResult& result) {
  if (capacity_ == 0) return;
  try {
    const Hash128 key = vm::BehaviourKey(program, controller_);
    if (const auto it = index_.find(key); it != index_.end()) {
      entries_.splice(entries_.begin(), entries_, it->second);
      return;
    }
    Store(key, result);
  } catch (const InputError&) {
    // not a program of this controller: nothing to remember
  }
}

void CachedEvaluator::Store(const Hash128& key, const sim::EpisodeResult& result) {
  entries_.emplace_front(key, result);
  index_[key] = entries_.begin();
  while (index_.size() > capacity_) {
    index_.erase(entries_.back().first);
    entries_.pop_back();
  }
}

void CachedEvaluator::Answer(std::uint64_t id, sim::EpisodeResult result) {
  result.steps = 0;
  result.simulated_seconds = 0.0;
  ready_.push_back({id, result});
  ++hits_;
}

}  // namespace sigel::eval
