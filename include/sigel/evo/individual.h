// One slot of the population: a program, its fitness and where it came from.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "sigel/common/enum_table.h"
#include "sigel/vm/program.h"

namespace sigel::evo {

// where an individual came from: X(enumerator, name as the store keeps it), in value order
#define SIGEL_ORIGINS(X)           \
  X(kRandom, "random")             \
  X(kImport, "import")             \
  X(kReproduction, "reproduction") \
  X(kMutation, "mutation")         \
  X(kCrossover, "crossover")

enum class Origin : std::uint8_t { SIGEL_ORIGINS(SIGEL_ENUMERATOR) };
inline constexpr auto kOrigins = SIGEL_ENUM_TABLE(Origin, SIGEL_ORIGINS);

constexpr std::string_view OriginName(Origin origin) { return kOrigins.Name(origin); }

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
