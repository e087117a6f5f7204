#include "sigel/evo/tournament.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

namespace sigel::evo {
namespace {

TEST(Tournament, AGenerationIsIntOfRateTimesPopulation) {
  EvolutionDef def;
  def.population = 100;
  def.tournaments_per_generation = 0.5;
  EXPECT_EQ(TournamentsPerGeneration(def), 50);
  def.population = 15;
  EXPECT_EQ(TournamentsPerGeneration(def), 7);
  def.tournaments_per_generation = 1.0;
  EXPECT_EQ(TournamentsPerGeneration(def), 15);
}

TEST(Tournament, DrawsDistinctPlayersOperatorsByWeightAndIds) {
  EvolutionDef def;
  def.population = 10;
  def.tournaments_per_generation = 100.0;
  def.reproduction = 1;
  def.mutation = 1;
  def.crossover = 2;
  Rng master(7);
  std::uint64_t next_id = 11;
  const std::vector<TournamentPlan> plans = DrawGeneration(def, master, next_id);
  ASSERT_EQ(plans.size(), 1000u);
  int counts[3] = {0, 0, 0};
  std::uint64_t expect_id = 11;
  std::set<std::uint64_t> seeds;
  for (const TournamentPlan& t : plans) {
    ++counts[static_cast<int>(t.op)];
    const std::set<int> distinct(t.players.begin(), t.players.begin() + t.player_count());
    EXPECT_EQ(static_cast<int>(distinct.size()), t.player_count());
    for (int i = 0; i < t.player_count(); ++i) {
      EXPECT_GE(t.players[static_cast<std::size_t>(i)], 0);
      EXPECT_LT(t.players[static_cast<std::size_t>(i)], 10);
    }
    EXPECT_EQ(t.first_id, expect_id);
    expect_id += t.op == Operator::kCrossover ? 2 : 1;
    seeds.insert(t.seed);
  }
  EXPECT_EQ(next_id, expect_id);
  EXPECT_EQ(seeds.size(), plans.size());
  EXPECT_NEAR(counts[0], 250, 60);
  EXPECT_NEAR(counts[1], 250, 60);
  EXPECT_NEAR(counts[2], 500, 70);
  // the same master state draws the same generation
  Rng again(7);
  std::uint64_t id2 = 11;
  const std::vector<TournamentPlan> replay = DrawGeneration(def, again, id2);
  for (std::size_t i = 0; i < plans.size(); ++i) {
    EXPECT_EQ(replay[i].seed, plans[i].seed);
    EXPECT_EQ(replay[i].players, plans[i].players);
  }
  EXPECT_EQ(again, master);
}

}  // namespace
}  // namespace sigel::evo
