// One run of the evolution: a population, its master random stream, and generations of
// steady-state tournaments played on the dependency schedule of the paper. Talks to the
// machines only through the Evaluator interface.
//
// Determinism: at the start of a generation the master stream draws every tournament in order
// (tournament.h); all variation inside a tournament uses only its own seed; fitness is a pure
// function of the program. A tournament plays once every earlier tournament on its slots has
// played and its slots hold evaluated individuals, so the state after a generation is the same
// for any number of workers and any order in which results arrive.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sigel/common/rng.h"
#include "sigel/eval/evaluator.h"
#include "sigel/evo/evolution_def.h"
#include "sigel/evo/evolution_state.h"
#include "sigel/evo/individual.h"
#include "sigel/vm/language.h"

namespace sigel::evo {

class Evolution {
 public:
  // a new run: `imported` programs fill the first slots (cycled up to import_count), random
  // programs the rest, drawn from streams seeded by the master stream
  Evolution(const EvolutionDef& def, const vm::Language& language, std::uint64_t seed,
            const std::vector<vm::Program>& imported = {}, int import_count = 0);

  // continues from a checkpoint
  Evolution(const EvolutionDef& def, const vm::Language& language, const EvolutionState& state);

  ~Evolution();
  Evolution(const Evolution&) = delete;  // a step under way refers to the population
  Evolution& operator=(const Evolution&) = delete;

  // --- playing, blocking ------------------------------------------------------------
  // evaluates every unevaluated slot (generation 0); returns its statistics
  GenerationStats EvaluatePopulation(eval::Evaluator& evaluator);
  // plays one generation of tournaments
  GenerationStats RunGeneration(eval::Evaluator& evaluator);

  // --- playing, step by step (for a caller that drives several runs on one evaluator) --
  // Start* submits what can be submitted at once; Deliver hands over one result of a job this
  // run submitted, which may submit more; once step_done(), Finish returns the statistics.
  // EvaluatePopulation and RunGeneration are Start* + Deliver(Receive()) until done + Finish.
  void StartEvaluation(eval::Evaluator& evaluator);
  void StartGeneration(eval::Evaluator& evaluator);
  void Deliver(const eval::EvalOutcome& outcome);
  bool step_done() const;
  GenerationStats Finish();

  const Population& population() const { return population_; }
  int generation() const { return generation_; }
  const Rng& master() const { return master_; }
  std::uint64_t next_id() const { return next_id_; }
  const Individual& Best() const;
  EvolutionState State() const;
  // the individuals made by the last EvaluatePopulation or RunGeneration, with their fitness,
  // in the order of their ids; includes children replaced again within the generation
  const std::vector<Individual>& created() const { return created_; }
  // FNV-1a 64 over every slot's binary program and fitness bits, as 16 hex digits
  std::string Digest() const;

 private:
  class Schedule;
  using Clock = std::chrono::steady_clock;

  void Begin(eval::Evaluator& evaluator, bool initial);
  GenerationStats Stats(const GenerationStats& partial) const;

  EvolutionDef def_;
  vm::Language language_;
  Rng master_;
  Population population_;
  int generation_ = 0;
  std::uint64_t next_id_ = 1;
  std::vector<Individual> created_;
  // the step under way
  std::unique_ptr<Schedule> schedule_;
  bool initial_ = false;
  GenerationStats step_;
  Clock::time_point started_;
  Clock::duration busy_{};
};

// the master stream of run `run` of an experiment with `seed`
std::uint64_t RunSeed(std::uint64_t seed, int run);

}  // namespace sigel::evo
