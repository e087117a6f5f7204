// Tournament semantics with fixed fitnesses (docs/evolution.md#tournaments-and-the-dependency-schedule):
// which slot receives each child for reproduction, mutation and crossover, ties to the player drawn
// first, and the best never lost. Fitness is a fixed function of an individual's id, so a plain
// model of the rules predicts the population after a generation exactly; results arrive in
// shuffled order.
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/rng.h"
#include "sigel/eval/evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/evo/tournament.h"
#include "sigel/vm/language.h"

namespace sigel::evo {
namespace {

// fitness of individual `id`: one of four levels, so that ties are common
double FitnessOf(std::uint64_t id) {
  std::uint64_t s = id * 0x9e3779b97f4a7c15ULL;
  return static_cast<double>(SplitMix64(s) % 4) * 0.25;
}

// answers the outstanding jobs in a random order with FitnessOf(id)
class FixedEvaluator final : public eval::Evaluator {
 public:
  explicit FixedEvaluator(std::uint64_t seed) : rng_(seed) {}
  void Submit(std::uint64_t id, const vm::Program& /*program*/) override { pending_.push_back(id); }
  eval::EvalOutcome Receive() override {
    const std::size_t pick = rng_.Below(pending_.size());
    std::swap(pending_[pick], pending_.back());
    const std::uint64_t id = pending_.back();
    pending_.pop_back();
    eval::EvalOutcome out;
    out.id = id;
    out.result.fitness = FitnessOf(id);
    out.result.steps = 1;
    return out;
  }
  int workers() const override { return 4; }

 private:
  Rng rng_;
  std::vector<std::uint64_t> pending_;
};

// what the model tracks per slot
struct Slot {
  std::uint64_t id = 0;
  double fitness = 0.0;
  std::uint64_t parent1 = kNoParent;
  std::uint64_t parent2 = kNoParent;
  Origin origin = Origin::kRandom;
};

EvolutionDef Def(int population, double rate, int reproduction, int mutation, int crossover) {
  EvolutionDef def;
  def.population = population;
  def.tournaments_per_generation = rate;
  def.min_length = 3;
  def.max_length = 12;
  def.reproduction = reproduction;
  def.mutation = mutation;
  def.crossover = crossover;
  return def;
}

// a generation-0 population with the fitness `fitness[i]` in slot i (ids 1..n)
EvolutionState Start(const std::vector<double>& fitness, std::uint64_t seed) {
  Evolution fresh(Def(static_cast<int>(fitness.size()), 0.5, 1, 1, 1), vm::Language::SigelWalking(), seed);
  EvolutionState state = fresh.State();
  for (std::size_t i = 0; i < fitness.size(); ++i) {
    state.population[i].fitness = fitness[i];
    state.population[i].evaluated = true;
  }
  return state;
}

// the rules of docs/evolution.md#tournaments-and-the-dependency-schedule applied to the model, plan by plan
std::vector<Slot> Predict(std::vector<Slot> slots, const std::vector<TournamentPlan>& plans) {
  auto contest = [&slots](int a, int b) {
    const auto ua = static_cast<std::size_t>(a);
    const auto ub = static_cast<std::size_t>(b);
    return slots[ua].fitness >= slots[ub].fitness ? std::pair{ua, ub} : std::pair{ub, ua};
  };
  for (const TournamentPlan& t : plans) {
    const auto [w1, l1] = contest(t.players[0], t.players[1]);
    if (t.op == Operator::kCrossover) {
      const auto [w2, l2] = contest(t.players[2], t.players[3]);
      const std::uint64_t a = slots[w1].id;
      const std::uint64_t b = slots[w2].id;
      slots[l1] = {t.first_id, FitnessOf(t.first_id), a, b, Origin::kCrossover};
      slots[l2] = {t.first_id + 1, FitnessOf(t.first_id + 1), a, b, Origin::kCrossover};
    } else if (t.op == Operator::kMutation) {
      slots[l1] = {t.first_id, FitnessOf(t.first_id), slots[w1].id, kNoParent, Origin::kMutation};
    } else {
      slots[l1] = {t.first_id, slots[w1].fitness, slots[w1].id, kNoParent, Origin::kReproduction};
    }
  }
  return slots;
}

std::vector<Slot> Observe(const Population& population) {
  std::vector<Slot> out;
  for (const Individual& ind : population) out.push_back({ind.id, ind.fitness, ind.parent1, ind.parent2, ind.origin});
  return out;
}

void ExpectSame(const std::vector<Slot>& got, const std::vector<Slot>& want, const char* what) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].id, want[i].id) << what << ", slot " << i;
    EXPECT_EQ(got[i].fitness, want[i].fitness) << what << ", slot " << i;
    EXPECT_EQ(got[i].parent1, want[i].parent1) << what << ", slot " << i;
    EXPECT_EQ(got[i].parent2, want[i].parent2) << what << ", slot " << i;
    EXPECT_EQ(got[i].origin, want[i].origin) << what << ", slot " << i;
  }
}

// plays one generation of `def` from `state` and returns the plans it played
std::vector<TournamentPlan> PlayOne(const EvolutionDef& def, Evolution& evolution, std::uint64_t shuffle) {
  Rng master = evolution.master();
  std::uint64_t next_id = evolution.next_id();
  std::vector<TournamentPlan> plans = DrawGeneration(def, master, next_id);
  FixedEvaluator evaluator(shuffle);
  evolution.RunGeneration(evaluator);
  return plans;
}

TEST(TournamentPlay, MutationChildReplacesTheLoserAndTheWinnerStays) {
  const EvolutionDef def = Def(2, 0.5, 0, 1, 0);  // one mutation tournament of slots 0 and 1
  for (const auto& fitness : {std::vector<double>{0.1, 0.9}, std::vector<double>{0.9, 0.1}}) {
    Evolution evolution(def, vm::Language::SigelWalking(), Start(fitness, 3));
    const Population before = evolution.population();
    const std::size_t winner = fitness[0] > fitness[1] ? 0 : 1;
    const std::size_t loser = 1 - winner;
    const std::vector<TournamentPlan> plans = PlayOne(def, evolution, 1);
    ASSERT_EQ(plans.size(), 1u);
    const Population& after = evolution.population();
    EXPECT_EQ(after[winner].id, before[winner].id);
    EXPECT_EQ(after[winner].program, before[winner].program);
    EXPECT_EQ(after[winner].fitness, fitness[winner]);
    EXPECT_EQ(after[loser].id, plans[0].first_id);
    EXPECT_EQ(after[loser].origin, Origin::kMutation);
    EXPECT_EQ(after[loser].parent1, before[winner].id);
    EXPECT_EQ(after[loser].fitness, FitnessOf(plans[0].first_id));
  }
}

TEST(TournamentPlay, ReproductionCopiesTheWinnerOverTheLoserWithItsFitness) {
  const EvolutionDef def = Def(2, 0.5, 1, 0, 0);
  Evolution evolution(def, vm::Language::SigelWalking(), Start({0.2, 0.7}, 4));
  const Population before = evolution.population();
  const std::vector<TournamentPlan> plans = PlayOne(def, evolution, 1);
  const Population& after = evolution.population();
  EXPECT_EQ(after[1].id, before[1].id);
  EXPECT_EQ(after[0].program, before[1].program);
  EXPECT_EQ(after[0].fitness, 0.7);
  EXPECT_EQ(after[0].id, plans[0].first_id);
  EXPECT_EQ(after[0].origin, Origin::kReproduction);
  EXPECT_EQ(after[0].parent1, before[1].id);
}

TEST(TournamentPlay, ATieGoesToThePlayerDrawnFirst) {
  for (const int op : {0, 1}) {
    const EvolutionDef def = Def(2, 0.5, op == 0 ? 1 : 0, op == 1 ? 1 : 0, 0);
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {  // seeds draw the two slots in either order
      Evolution evolution(def, vm::Language::SigelWalking(), Start({0.5, 0.5}, seed));
      const Population before = evolution.population();
      const std::vector<TournamentPlan> plans = PlayOne(def, evolution, seed);
      const auto first = static_cast<std::size_t>(plans[0].players[0]);
      const auto second = static_cast<std::size_t>(plans[0].players[1]);
      EXPECT_EQ(evolution.population()[first].id, before[first].id) << "seed " << seed;
      EXPECT_EQ(evolution.population()[second].id, plans[0].first_id) << "seed " << seed;
      EXPECT_EQ(evolution.population()[second].parent1, before[first].id) << "seed " << seed;
    }
  }
}

TEST(TournamentPlay, CrossoverChildrenReplaceTheLosersOfBothContests) {
  const EvolutionDef def = Def(4, 0.25, 0, 0, 1);  // one crossover tournament of all four slots
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Evolution evolution(def, vm::Language::SigelWalking(), Start({0.4, 0.1, 0.8, 0.3}, seed));
    const Population before = evolution.population();
    const std::vector<TournamentPlan> plans = PlayOne(def, evolution, seed);
    ASSERT_EQ(plans[0].op, Operator::kCrossover);
    const auto& p = plans[0].players;
    auto better = [&](int a, int b) {
      return before[static_cast<std::size_t>(a)].fitness >= before[static_cast<std::size_t>(b)].fitness;
    };
    const auto w1 = static_cast<std::size_t>(better(p[0], p[1]) ? p[0] : p[1]);
    const auto l1 = static_cast<std::size_t>(better(p[0], p[1]) ? p[1] : p[0]);
    const auto w2 = static_cast<std::size_t>(better(p[2], p[3]) ? p[2] : p[3]);
    const auto l2 = static_cast<std::size_t>(better(p[2], p[3]) ? p[3] : p[2]);
    const Population& after = evolution.population();
    EXPECT_EQ(after[w1].id, before[w1].id);
    EXPECT_EQ(after[w2].id, before[w2].id);
    EXPECT_EQ(after[l1].id, plans[0].first_id);
    EXPECT_EQ(after[l2].id, plans[0].first_id + 1);
    for (const std::size_t l : {l1, l2}) {
      EXPECT_EQ(after[l].origin, Origin::kCrossover);
      EXPECT_EQ(after[l].parent1, before[w1].id);
      EXPECT_EQ(after[l].parent2, before[w2].id);
    }
  }
}

// many tournaments per generation, all three operators, ties: the whole population after each
// generation is what the rules predict, and the best is never lost
TEST(TournamentPlay, WholeGenerationsFollowTheRules) {
  const EvolutionDef def = Def(10, 1.5, 20, 40, 40);
  std::vector<double> fitness;
  for (std::uint64_t id = 1; id <= 10; ++id) fitness.push_back(FitnessOf(id));
  Evolution evolution(def, vm::Language::SigelWalking(), Start(fitness, 21));
  int crossovers = 0;
  int mutations = 0;
  int reproductions = 0;
  for (int g = 1; g <= 12; ++g) {
    const std::vector<Slot> before = Observe(evolution.population());
    double best_before = 0.0;
    for (const Slot& s : before) best_before = std::max(best_before, s.fitness);
    const std::vector<TournamentPlan> plans = PlayOne(def, evolution, static_cast<std::uint64_t>(g));
    for (const TournamentPlan& t : plans) {
      crossovers += t.op == Operator::kCrossover ? 1 : 0;
      mutations += t.op == Operator::kMutation ? 1 : 0;
      reproductions += t.op == Operator::kReproduction ? 1 : 0;
    }
    ExpectSame(Observe(evolution.population()), Predict(before, plans), "after a generation");
    EXPECT_GE(evolution.Best().fitness, best_before) << "generation " << g;
  }
  EXPECT_GT(crossovers, 10);
  EXPECT_GT(mutations, 10);
  EXPECT_GT(reproductions, 5);
}

}  // namespace
}  // namespace sigel::evo
