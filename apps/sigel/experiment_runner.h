// Running an experiment into its store: every unfinished run, generation by generation, each
// generation one transaction; Ctrl-C stops at the next generation boundary.
#pragma once

#include <string>
#include <vector>

#include "sigel/config/experiment.h"
#include "sigel/eval/evaluator.h"
#include "sigel/evo/individual.h"
#include "sigel/store/store.h"
#include "sigel/vm/program.h"

namespace sigel::app {

struct RunnerOptions {
  int threads = 0;  // 0: every core
  bool quiet = false;
};

// runs or continues every unfinished run on `evaluator` (null: the threads backend with
// o.threads); returns false if Ctrl-C stopped it
bool RunExperiment(const config::Experiment& e, store::Store& store, const std::string& out, const RunnerOptions& o,
                   eval::Evaluator* evaluator = nullptr);

// programs to seed a population with: a program file, a folder of program files (by file name),
// or an output folder of sigel run (every run's latest population, best first)
std::vector<vm::Program> ImportPrograms(const std::string& path);

// the programs `[init] import` names, each checked against the experiment's language (empty
// when nothing is imported); throws InputError naming the program and line
std::vector<vm::Program> CheckedImports(const config::Experiment& e);

// "# individual: ..." header and program text of each individual
std::string FormatIndividuals(const evo::Population& population, int run, int generation);

}  // namespace sigel::app
