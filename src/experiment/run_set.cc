#include "sigel/experiment/run_set.h"

#include <algorithm>
#include <cassert>
#include <memory>
#include <optional>

namespace sigel::experiment {

// what a lane's cache submits to: the shared evaluator, under an id unique across lanes
class RunSet::Route final : public eval::Evaluator {
 public:
  Route(RunSet& set, std::size_t lane) : set_(set), lane_(lane) {}
  void Submit(std::uint64_t id, const vm::Program& program) override { set_.Submit(lane_, id, program); }
  eval::EvalOutcome Receive() override {
    assert(false && "the run set receives for its lanes");
    return {};
  }
  int workers() const override { return set_.shared_.workers(); }

 private:
  RunSet& set_;
  std::size_t lane_;
};

RunSet::RunSet(eval::Evaluator& shared) : shared_(shared) {}
RunSet::~RunSet() = default;

std::size_t RunSet::Add(evo::Evolution& evolution, int generations, const vm::ControllerDef& controller,
                        std::size_t cache_entries) {
  const std::size_t lane = lanes_.size();
  Lane l;
  l.evolution = &evolution;
  l.generations = generations;
  l.route = std::make_unique<Route>(*this, lane);
  l.cache = std::make_unique<eval::CachedEvaluator>(*l.route, controller, cache_entries);
  lanes_.push_back(std::move(l));
  return lane;
}

void RunSet::Submit(std::size_t lane, std::uint64_t id, const vm::Program& program) {
  const std::uint64_t job = next_job_++;
  jobs_[job] = {lane, id};
  shared_.Submit(job, program);
}

bool RunSet::Advance(std::size_t lane, const Callbacks& callbacks) {
  Lane& l = lanes_[lane];
  evo::Evolution& evolution = *l.evolution;
  while (true) {
    while (std::optional<eval::EvalOutcome> outcome = l.cache->Next()) {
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
    eval::EvalOutcome outcome = shared_.Receive();
    const auto it = jobs_.find(outcome.id);
    assert(it != jobs_.end());
    const auto [lane, id] = it->second;
    jobs_.erase(it);
    outcome.id = id;
    lanes_[lane].cache->Accept(outcome);
    if (!Advance(lane, callbacks)) {
      lanes_[lane].active = false;
      --active;
    }
  }
}

}  // namespace sigel::experiment
