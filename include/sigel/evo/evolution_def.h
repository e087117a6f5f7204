// Parameters of the genetic programming system (the [evolution] table of an experiment).
#pragma once

namespace sigel::evo {

struct EvolutionDef {
  int population = 100;
  int generations = 300;
  double tournaments_per_generation = 0.5;  // a generation is int(this x population) tournaments
  int min_length = 100;
  int max_length = 1000;
  int reproduction = 15;  // relative weights of the three operators
  int mutation = 5;
  int crossover = 80;
  double segment_swap = 0.0;  // share of crossovers done as SIGEL's two-point segment swap
};

// the number of tournaments in one generation
int TournamentsPerGeneration(const EvolutionDef& def);

}  // namespace sigel::evo
