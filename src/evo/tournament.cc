#include "sigel/evo/tournament.h"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <vector>

namespace sigel::evo {

int TournamentsPerGeneration(const EvolutionDef& def) {
  return static_cast<int>(def.tournaments_per_generation * def.population);
}

std::vector<TournamentPlan> DrawGeneration(const EvolutionDef& def, Rng& master, std::uint64_t& next_id) {
  const int count = TournamentsPerGeneration(def);
  const auto reproduction = static_cast<std::uint64_t>(def.reproduction);
  const auto mutation = static_cast<std::uint64_t>(def.mutation);
  const std::uint64_t total = reproduction + mutation + static_cast<std::uint64_t>(def.crossover);
  assert(total > 0);
  std::vector<TournamentPlan> plans(static_cast<std::size_t>(count));
  for (TournamentPlan& t : plans) {
    const std::uint64_t r = master.Below(total);
    if (r < reproduction) {
      t.op = Operator::kReproduction;
    } else if (r < reproduction + mutation) {
      t.op = Operator::kMutation;
    } else {
      t.op = Operator::kCrossover;
    }
    assert(def.population >= t.player_count());
    for (int i = 0; i < t.player_count(); ++i) {
      int slot = 0;
      do {
        slot = static_cast<int>(master.Below(static_cast<std::uint64_t>(def.population)));
      } while (std::find(t.players.begin(), t.players.begin() + i, slot) != t.players.begin() + i);
      t.players[static_cast<std::size_t>(i)] = slot;
    }
    t.seed = master.Next();
    t.first_id = next_id;
    next_id += t.op == Operator::kCrossover ? 2 : 1;
  }
  return plans;
}

}  // namespace sigel::evo
