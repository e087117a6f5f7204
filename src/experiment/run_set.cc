#include "sigel/experiment/run_set.h"

#include <algorithm>
#include <cassert>
#include <memory>
#include <optional>
#include <utility>

namespace sigel::experiment {

RunSet::RunSet(eval::Evaluator& shared) : shared_(shared) {}
RunSet::~RunSet() = default;

std::size_t RunSet::Add(evo::Evolution& evolution, int generations, const vm::ControllerDef& controller,
                        std::size_t cache_entries) {
  const std::size_t lane = lanes_.size();
  Lane l;
  l.evolution = &evolution;
  l.generations = generations;
  l.cache = std::make_unique<eval::CachedEvaluator>(shared_.AddClient(), controller, cache_entries);
  assert(shared_.clients() == lane + 1);  // client numbers are lane numbers
  lanes_.push_back(std::move(l));
  return lane;
}

bool RunSet::Advance(std::size_t lane, const Callbacks& callbacks) {
  Lane& l = lanes_[lane];
  evo::Evolution& evolution = *l.evolution;
  while (true) {
    while (std::optional<eval::EvalOutcome> outcome = l.cache->TryReceive()) {
      if (callbacks.evaluation) callbacks.evaluation(lane, *outcome);
      evolution.Deliver(*outcome);
    }
    if (!evolution.step_done()) return true;
    const evo::GenerationStats stats = evolution.Finish();
    const bool go = !callbacks.generation || callbacks.generation(lane, stats);
    if (!go || evolution.generation() >= l.generations) return false;
    evolution.StartGeneration(*l.cache);
  }
}

void RunSet::Play(const Callbacks& callbacks, std::size_t concurrent) {
  if (concurrent == 0) concurrent = lanes_.size();
  std::size_t next = 0;
  std::size_t active = 0;
  bool starting = true;
  while (true) {
    // start lanes while there is room
    while (starting && active < concurrent && next < lanes_.size()) {
      const std::size_t lane = next++;
      if (callbacks.start && !callbacks.start(lane)) {
        starting = false;
        break;
      }
      Lane& l = lanes_[lane];
      const evo::Population& population = l.evolution->population();
      const bool fresh =
          std::any_of(population.begin(), population.end(), [](const evo::Individual& ind) { return !ind.evaluated; });
      if (fresh) {
        l.evolution->StartEvaluation(*l.cache);
      } else if (l.evolution->generation() < l.generations) {
        l.evolution->StartGeneration(*l.cache);
      } else {
        continue;  // nothing left to play
      }
      l.active = true;
      ++active;
      if (!Advance(lane, callbacks)) {
        l.active = false;
        --active;
      }
    }
    if (active == 0) return;
    // the next result of any lane: kept for its client, where the lane's cache finds it
    const std::size_t lane = shared_.ReceiveAny();
    if (!Advance(lane, callbacks)) {
      lanes_[lane].active = false;
      --active;
    }
  }
}

}  // namespace sigel::experiment
