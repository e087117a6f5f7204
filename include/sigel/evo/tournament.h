// Steady-state tournaments (docs/evolution.md#tournaments-and-the-dependency-schedule) and how one
// generation of them is drawn (docs/evolution.md#the-determinism-contract).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sigel/common/rng.h"
#include "sigel/evo/evolution_def.h"

namespace sigel::evo {

enum class Operator : std::uint8_t { kReproduction, kMutation, kCrossover };

// Reproduction and mutation: players[0] vs players[1]; the winner's copy or mutant replaces the
// loser. Crossover: players[0] vs [1] and [2] vs [3]; the winners' two children replace the two
// losers. Ties go to the player drawn first.
struct TournamentPlan {
  Operator op = Operator::kMutation;
  std::array<int, 4> players{};  // distinct slots; 2 used unless crossover
  std::uint64_t seed = 0;        // the tournament's own random stream
  std::uint64_t first_id = 0;    // ids of the children it makes: first_id, first_id + 1

  int player_count() const { return op == Operator::kCrossover ? 4 : 2; }
};

// draws, in order from the master stream, every tournament's operator (roulette over the
// weights), its distinct players (Below(population), redrawn on repeats) and its seed; child ids
// are handed out from `next_id`, which is advanced
std::vector<TournamentPlan> DrawGeneration(const EvolutionDef& def, Rng& master, std::uint64_t& next_id);

}  // namespace sigel::evo
