// The experiment engine: an output folder of an experiment (its database, docs/store.md), which
// runs or resumes every unfinished run on the evaluator its caller built (threads, MPI ranks),
// reports through an Observer, stops on a StopToken at a generation boundary with everything
// stored, and answers queries about runs, populations and the best individuals. The CLI and the
// dashboard both drive it; it prints nothing.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sigel/config/experiment.h"
#include "sigel/eval/evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/evo/individual.h"
#include "sigel/experiment/observer.h"
#include "sigel/experiment/stop_token.h"
#include "sigel/store/store.h"
#include "sigel/vm/program.h"

namespace sigel::sim {
class Robot;
}

namespace sigel::experiment {

struct RunOptions {
  // every unfinished run at once on the one evaluator (the results are the same either way)
  bool side_by_side = true;
  // go on although the robot model (or the imported programs) differ from those the folder
  // started with; otherwise Run refuses, naming the file and what changed
  bool accept_changed_model = false;
  // the robot the evaluator evaluates on, where it was loaded in this process (RunLocally's):
  // checked against the folder and described to the observer without loading it again. Null
  // (MPI, whose ranks load their own): loaded here for the check only.
  const sim::Robot* robot = nullptr;
};

// an individual with where it was found
struct Found {
  int run = 0;
  int generation = 0;  // the population it is in
  evo::Individual individual;
};

class OutputFolder {
 public:
  // --- opening ----------------------------------------------------------------
  // a new output folder for `e`, read from the file `source` (its text is stored as given);
  // refuses a folder that holds results unless `replace`. Writes DIR/experiment.toml beside.
  static OutputFolder Create(const std::string& dir, const config::Experiment& e, const std::string& source,
                             bool replace);
  // an existing output folder; `write` takes the folder's lock (to run)
  static OutputFolder Open(const std::string& dir, bool write);

  OutputFolder(OutputFolder&&) noexcept;
  OutputFolder& operator=(OutputFolder&&) noexcept;
  ~OutputFolder();

  const std::string& dir() const { return dir_; }
  const config::Experiment& experiment() const { return experiment_; }
  const store::Store& store() const { return store_; }

  // --- running ------------------------------------------------------------------
  // runs or continues every unfinished run, side by side on `evaluator` (run_set.h), each
  // generation of each run one transaction; returns the summary also given to
  // observer.ExperimentFinished
  ExperimentSummary Run(eval::Evaluator& evaluator, Observer& observer, StopToken stop = {},
                        const RunOptions& options = {});
  bool finished() const;

  // --- queries --------------------------------------------------------------------
  std::vector<store::RunRecord> Runs() const { return store_.Runs(); }
  std::vector<evo::GenerationStats> Stats(int run) const { return store_.Stats(run); }
  // the population after `generation` (-1: the latest) of `run`
  evo::Population Population(int run, int generation = -1) const { return store_.PopulationAt(run, generation); }
  // the fittest individual of the latest (or `generation`'s) population of `run`, or of every run;
  // the first of equals in run and slot order. Throws InputError for a run that does not exist.
  std::optional<Found> Best(std::optional<int> run = std::nullopt, std::optional<int> generation = std::nullopt) const;

 private:
  OutputFolder(std::string dir, config::Experiment e, store::Store store);

  std::string dir_;
  config::Experiment experiment_;
  store::Store store_;
};

// --- the local backend ----------------------------------------------------------------

// folder.Run on `threads` worker threads of this process (0: every core), each evaluating on the
// experiment's robot, loaded once; options.robot is that robot
ExperimentSummary RunLocally(OutputFolder& folder, int threads, Observer& observer, StopToken stop = {},
                             RunOptions options = {});

// --- imports ------------------------------------------------------------------------

// programs to seed a population with: a program file, a folder of program files (by file name),
// or an output folder of sigel run (every run's latest population, best first)
std::vector<vm::Program> ImportPrograms(const std::string& path, const vm::ControllerDef& controller);

// the programs `[init] import` names, each checked against the experiment's language (empty
// when nothing is imported); throws InputError naming the program and line
std::vector<vm::Program> CheckedImports(const config::Experiment& e);

}  // namespace sigel::experiment
