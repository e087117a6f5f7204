// An evaluation cache in front of any evaluator. An evaluation is a pure function of the robot,
// the experiment's settings and the program's behaviour, and behaviour is keyed exactly by the
// program's effective code (vm::BehaviourKey: introns stripped, their time folded in). So a job
// whose key was evaluated before is answered from the cache, and one whose key is still being
// evaluated waits for that result: results are bit-identical with and without the cache.
// A cached answer has steps = 0 (nothing was simulated). Memory is bounded: the least recently
// used entries beyond `capacity` are dropped (about 100 bytes each; docs/evolution.md).
#pragma once

#include <cstdint>
#include <deque>
#include <list>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "sigel/common/hash.h"
#include "sigel/eval/evaluator.h"
#include "sigel/vm/controller_def.h"

namespace sigel::eval {

class CachedEvaluator final : public Evaluator {
 public:
  // capacity 0: no cache, every job goes to `inner`
  CachedEvaluator(Evaluator& inner, const vm::ControllerDef& controller, std::size_t capacity);

  void Submit(std::uint64_t id, const vm::Program& program) override;
  EvalOutcome Receive() override;
  // an answer from the cache, or else whatever `inner` has at hand
  std::optional<EvalOutcome> TryReceive() override;
  int workers() const override { return inner_.workers(); }

  // remembers a result known from elsewhere (a stored individual, when a run resumes)
  void Remember(const vm::Program& program, const sim::EpisodeResult& result);

  // jobs answered without simulating them, since construction
  std::int64_t hits() const { return hits_; }
  std::size_t size() const { return index_.size(); }

 private:
  using Entry = std::pair<Hash128, sim::EpisodeResult>;

  // a result of `inner`: ready, stored, and the answer of the jobs that wait for its key
  void Accept(const EvalOutcome& outcome);
  EvalOutcome Pop();
  void Store(const Hash128& key, const sim::EpisodeResult& result);
  void Answer(std::uint64_t id, sim::EpisodeResult result);

  Evaluator& inner_;
  vm::ControllerDef controller_;
  std::size_t capacity_;
  std::list<Entry> entries_;  // most recently used first
  std::unordered_map<Hash128, std::list<Entry>::iterator, Hash128Hasher> index_;
  // jobs sent to `inner`: id -> key; and the later jobs of the same key that wait for it
  std::unordered_map<std::uint64_t, Hash128> running_;
  std::unordered_map<Hash128, std::vector<std::uint64_t>, Hash128Hasher> waiting_;
  std::deque<EvalOutcome> ready_;  // answered without the inner evaluator
  std::int64_t hits_ = 0;
};

}  // namespace sigel::eval
