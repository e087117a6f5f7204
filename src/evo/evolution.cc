#include "sigel/evo/evolution.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/hash.h"
#include "sigel/evo/tournament.h"
#include "sigel/evo/variation.h"
#include "sigel/vm/program_binary.h"
#include "sigel/vm/program_generator.h"

namespace sigel::evo {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

// one generation's tournaments on the dependency schedule, played as results arrive; with no
// plans, generation 0: the evaluation of every unevaluated slot
class Evolution::Schedule {
 public:
  Schedule(Population& population, std::vector<TournamentPlan> plans, const EvolutionDef& def,
           const vm::Language& language, int generation, eval::Evaluator& evaluator, std::vector<Individual>& created)
      : population_(population),
        created_(created),
        plans_(std::move(plans)),
        def_(def),
        language_(language),
        generation_(generation),
        evaluator_(evaluator),
        queue_(population.size()),
        cursor_(population.size(), 0),
        played_(plans_.size(), false) {
    for (std::size_t t = 0; t < plans_.size(); ++t) {
      for (int i = 0; i < plans_[t].player_count(); ++i) queue_[Slot(t, i)].push_back(t);
    }
  }

  // submits what can be submitted now
  void Start(bool initial) {
    if (initial) {
      for (std::size_t i = 0; i < population_.size(); ++i) {
        if (population_[i].evaluated) continue;
        pending_[population_[i].id] = i;
        evaluator_.Submit(population_[i].id, population_[i].program);
      }
      return;
    }
    for (std::size_t t = 0; t < plans_.size(); ++t) TryPlay(t);
  }

  bool done() const { return played_count_ == plans_.size() && pending_.empty(); }
  bool waiting_for(std::uint64_t id) const { return pending_.count(id) != 0; }

  // one result: the slot is evaluated, and the tournaments waiting on it may play
  void Deliver(const eval::EvalOutcome& outcome, GenerationStats& stats) {
    const auto it = pending_.find(outcome.id);
    assert(it != pending_.end());
    const std::size_t slot = it->second;
    pending_.erase(it);
    population_[slot].fitness = outcome.result.fitness;
    population_[slot].evaluated = true;
    if (!plans_.empty()) created_.push_back(population_[slot]);
    ++stats.evaluations;
    stats.simulated_steps += outcome.result.steps;
    if (!plans_.empty()) TryNext(slot);
  }

 private:
  std::size_t Slot(std::size_t t, int i) const {
    return static_cast<std::size_t>(plans_[t].players[static_cast<std::size_t>(i)]);
  }

  bool Ready(std::size_t t) const {
    if (played_[t]) return false;
    for (int i = 0; i < plans_[t].player_count(); ++i) {
      const std::size_t s = Slot(t, i);
      if (queue_[s][cursor_[s]] != t || !population_[s].evaluated) return false;
    }
    return true;
  }

  void TryNext(std::size_t slot) {
    if (cursor_[slot] < queue_[slot].size()) TryPlay(queue_[slot][cursor_[slot]]);
  }

  void TryPlay(std::size_t first) {
    std::vector<std::size_t> work{first};
    while (!work.empty()) {
      const std::size_t t = work.back();
      work.pop_back();
      if (!Ready(t)) continue;
      Play(t);
      for (int i = 0; i < plans_[t].player_count(); ++i) {
        const std::size_t s = Slot(t, i);
        ++cursor_[s];
        if (cursor_[s] < queue_[s].size()) work.push_back(queue_[s][cursor_[s]]);
      }
    }
  }

  // the better of two slots; a tie goes to the one drawn first
  std::pair<std::size_t, std::size_t> Contest(std::size_t first, std::size_t second) const {
    return population_[first].fitness >= population_[second].fitness ? std::pair{first, second}
                                                                     : std::pair{second, first};
  }

  void Place(std::size_t slot, vm::Program program, std::uint64_t id, Origin origin, std::uint64_t p1,
             std::uint64_t p2) {
    Individual& child = population_[slot];
    child.program = std::move(program);
    child.id = id;
    child.parent1 = p1;
    child.parent2 = p2;
    child.origin = origin;
    child.generation = generation_;
    child.evaluated = false;
    child.fitness = 0.0;
    pending_[id] = slot;
    evaluator_.Submit(id, child.program);
  }

  void Play(std::size_t t) {
    const TournamentPlan& plan = plans_[t];
    played_[t] = true;
    ++played_count_;
    Rng rng(plan.seed);
    const LengthLimits limits{static_cast<std::size_t>(def_.min_length), static_cast<std::size_t>(def_.max_length)};
    const auto [w1, l1] = Contest(Slot(t, 0), Slot(t, 1));
    if (plan.op == Operator::kCrossover) {
      const auto [w2, l2] = Contest(Slot(t, 2), Slot(t, 3));
      const bool swap = rng.Unit() < def_.segment_swap;
      auto children = swap
                          ? SegmentSwap(population_[w1].program, population_[w2].program, limits, language_, rng)
                          : OnePointCrossover(population_[w1].program, population_[w2].program, limits, language_, rng);
      const std::uint64_t a = population_[w1].id;
      const std::uint64_t b = population_[w2].id;
      Place(l1, std::move(children.first), plan.first_id, Origin::kCrossover, a, b);
      Place(l2, std::move(children.second), plan.first_id + 1, Origin::kCrossover, a, b);
      return;
    }
    if (plan.op == Operator::kMutation) {
      Place(l1, Mutate(population_[w1].program, limits, language_, rng), plan.first_id, Origin::kMutation,
            population_[w1].id, kNoParent);
      return;
    }
    // reproduction: a copy, fitness and all
    Individual copy = population_[w1];
    copy.parent1 = copy.id;
    copy.parent2 = kNoParent;
    copy.id = plan.first_id;
    copy.origin = Origin::kReproduction;
    copy.generation = generation_;
    created_.push_back(copy);
    population_[l1] = std::move(copy);
  }

  Population& population_;
  std::vector<Individual>& created_;
  std::vector<TournamentPlan> plans_;
  const EvolutionDef& def_;
  const vm::Language& language_;
  int generation_;
  eval::Evaluator& evaluator_;
  std::vector<std::vector<std::size_t>> queue_;  // per slot: the tournaments on it, in order
  std::vector<std::size_t> cursor_;              // per slot: the next of them to play
  std::vector<bool> played_;
  std::size_t played_count_ = 0;
  std::unordered_map<std::uint64_t, std::size_t> pending_;  // evaluation id -> slot
};

std::uint64_t RunSeed(std::uint64_t seed, int run) {
  std::uint64_t state = seed;
  std::uint64_t out = 0;
  for (int i = 0; i <= run; ++i) out = SplitMix64(state);
  return out;
}

Evolution::Evolution(const EvolutionDef& def, const vm::Language& language, std::uint64_t seed,
                     const std::vector<vm::Program>& imported, int import_count)
    : def_(def), language_(language), master_(seed) {
  population_.resize(static_cast<std::size_t>(def.population));
  for (std::size_t i = 0; i < population_.size(); ++i) {
    Individual& ind = population_[i];
    Rng stream(master_.Next());
    ind.id = next_id_++;
    if (static_cast<int>(i) < import_count && !imported.empty()) {
      ind.program = imported[i % imported.size()];
      ind.origin = Origin::kImport;
    } else {
      ind.program = vm::RandomProgram(language, static_cast<std::size_t>(def.min_length),
                                      static_cast<std::size_t>(def.max_length), stream);
    }
  }
}

Evolution::Evolution(const EvolutionDef& def, const vm::Language& language, const EvolutionState& state)
    : def_(def),
      language_(language),
      master_(Rng::FromState(state.master)),
      population_(state.population),
      generation_(state.generation),
      next_id_(state.next_id) {}

EvolutionState Evolution::State() const { return {generation_, master_.state(), next_id_, population_}; }

Evolution::~Evolution() = default;

GenerationStats Evolution::EvaluatePopulation(eval::Evaluator& evaluator) {
  StartEvaluation(evaluator);
  while (!step_done()) Deliver(evaluator.Receive());
  return Finish();
}

GenerationStats Evolution::RunGeneration(eval::Evaluator& evaluator) {
  StartGeneration(evaluator);
  while (!step_done()) Deliver(evaluator.Receive());
  return Finish();
}

void Evolution::StartEvaluation(eval::Evaluator& evaluator) { Begin(evaluator, true); }

void Evolution::StartGeneration(eval::Evaluator& evaluator) { Begin(evaluator, false); }

void Evolution::Begin(eval::Evaluator& evaluator, bool initial) {
  assert(!schedule_ && "a step is already under way");
  started_ = Clock::now();
  const auto begin = started_;
  if (!initial) ++generation_;
  step_ = GenerationStats{};
  step_.generation = generation_;
  created_.clear();
  std::vector<TournamentPlan> plans;
  if (!initial) plans = DrawGeneration(def_, master_, next_id_);
  initial_ = initial;
  schedule_ =
      std::make_unique<Schedule>(population_, std::move(plans), def_, language_, generation_, evaluator, created_);
  schedule_->Start(initial);
  busy_ = Clock::now() - begin;
}

void Evolution::Deliver(const eval::EvalOutcome& outcome) {
  assert(schedule_ && schedule_->waiting_for(outcome.id));
  const auto begin = Clock::now();
  schedule_->Deliver(outcome, step_);
  busy_ += Clock::now() - begin;
}

bool Evolution::step_done() const { return schedule_ && schedule_->done(); }

GenerationStats Evolution::Finish() {
  assert(step_done());
  const auto begin = Clock::now();
  schedule_.reset();
  if (initial_) {
    for (const Individual& ind : population_) created_.push_back(ind);
  } else {
    std::sort(created_.begin(), created_.end(), [](const Individual& a, const Individual& b) { return a.id < b.id; });
  }
  const auto end = Clock::now();
  step_.wall_seconds = Seconds(end - started_);
  step_.busy_seconds = Seconds(busy_ + (end - begin));
  return Stats(step_);
}

GenerationStats Evolution::Stats(const GenerationStats& partial) const {
  GenerationStats s = partial;
  if (population_.empty()) return s;
  s.best = s.worst = population_.front().fitness;
  double sum = 0.0;
  for (const Individual& ind : population_) {
    s.best = std::max(s.best, ind.fitness);
    s.worst = std::min(s.worst, ind.fitness);
    sum += ind.fitness;
  }
  s.mean = sum / static_cast<double>(population_.size());
  return s;
}

const Individual& Evolution::Best() const {
  assert(!population_.empty());
  // the first of the best, so that ties resolve the same way everywhere
  return *std::max_element(population_.begin(), population_.end(),
                           [](const Individual& a, const Individual& b) { return a.fitness < b.fitness; });
}

std::string Evolution::Digest() const {
  std::uint64_t h = kFnvOffset;
  for (const Individual& ind : population_) {
    h = Fnv1a64(vm::EncodeProgram(ind.program), h);
    std::uint64_t bits = 0;
    std::memcpy(&bits, &ind.fitness, sizeof bits);
    std::array<std::uint8_t, 9> tail{};
    for (std::size_t k = 0; k < 8; ++k) tail[k] = static_cast<std::uint8_t>(bits >> (8 * k));
    tail[8] = ind.evaluated ? 1 : 0;
    h = Fnv1a64(tail, h);
  }
  return fmt::format("{:016x}", h);
}

}  // namespace sigel::evo
