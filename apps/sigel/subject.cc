#include "apps/sigel/subject.h"

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/experiment/output_folder.h"
#include "sigel/vm/program_text.h"

namespace sigel::app {

void AddSubjectOptions(CLI::App& cmd, SubjectOptions& o, const char* verb) {
  cmd.add_option("target", o.target,
                 "built-in robot name or MJCF, URDF or SIGEL .rrb path; with --best an output folder")
      ->required();
  cmd.add_option("program", o.program, "program text file (not with --best)");
  cmd.add_flag("--best", o.best,
               fmt::format("{} the best individual of the output folder TARGET, with its experiment", verb));
  cmd.add_option("--run", o.run, "with --best: the best of this run only");
  cmd.add_option("--experiment", o.experiment, "experiment file for every other parameter");
}

Subject LoadSubject(const SubjectOptions& o, const char* command) {
  Subject s;
  if (o.best) {
    if (!o.program.empty()) throw InputError(fmt::format("--best takes the best of {}; give no PROGRAM", o.target));
    if (!o.experiment.empty()) throw InputError("--experiment: --best uses the output folder's own experiment");
    const experiment::OutputFolder folder = experiment::OutputFolder::Open(o.target, false);
    const std::optional<experiment::Found> found = folder.Best(o.run);
    if (!found) throw InputError(fmt::format("{}: no stored population yet", o.target));
    s.experiment = folder.experiment();
    s.program = found->individual.program;
    s.what = fmt::format("best of {}: run {}, generation {}, individual {}", o.target, found->run, found->generation,
                         found->individual.id);
    s.stored_fitness = found->individual.fitness;
    s.run = found->run;
    s.generation = found->generation;
    s.individual = static_cast<std::int64_t>(found->individual.id);
    s.source = fmt::format("{} with the command-line options", o.target);
    return s;
  }
  if (o.program.empty()) {
    throw InputError(fmt::format("sigel {0} ROBOT PROGRAM, or sigel {0} DIR --best: no PROGRAM given", command));
  }
  if (o.run) throw InputError("--run: only with --best");
  if (!o.experiment.empty()) s.experiment = config::LoadExperiment(o.experiment);
  s.experiment.robot.model = o.target;
  s.program = vm::LoadProgramFile(o.program, s.experiment.controller);
  s.what = fmt::format("program {} ({} lines)", o.program, s.program.size());
  s.source = o.experiment.empty() ? "command line" : o.experiment;
  return s;
}

}  // namespace sigel::app
