// One slot of the population: a program, its fitness and where it came from.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "sigel/vm/program.h"

namespace sigel::evo {

enum class Origin : std::uint8_t { kRandom, kImport, kReproduction, kMutation, kCrossover };
std::string_view OriginName(Origin origin);

inline constexpr std::uint64_t kNoParent = 0;

struct Individual {
  vm::Program program;
  double fitness = 0.0;
  bool evaluated = false;
  std::uint64_t id = 0;  // 1, 2, ... in the order of creation; deterministic
  std::uint64_t parent1 = kNoParent;
  std::uint64_t parent2 = kNoParent;
  Origin origin = Origin::kRandom;
  int generation = 0;  // in which it was made
};

using Population = std::vector<Individual>;

}  // namespace sigel::evo
