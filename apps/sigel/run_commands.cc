// sigel run, resume, status, export: experiments and their stores.
#include <cctype>
#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/sigel/commands.h"
#include "apps/sigel/experiment_overrides.h"
#include "apps/sigel/progress_observer.h"
#include "sigel/common/error.h"
#include "sigel/common/json_text.h"
#include "sigel/common/text_file.h"
#include "sigel/config/experiment.h"
#include "sigel/config/experiment_keys.h"
#include "sigel/eval/evaluator.h"
#include "sigel/eval/mpi_session.h"
#include "sigel/evo/evolution.h"
#include "sigel/experiment/output_folder.h"
#include "sigel/experiment/stop_token.h"
#include "sigel/export/c_controller.h"
#include "sigel/sim/robot.h"
#include "sigel/store/store.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_text.h"

namespace sigel::app {

namespace fs = std::filesystem;

namespace {

// a run ended by Ctrl-C: not a success, and not a usage error
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

// what `run` and `resume` share
// worker threads on one machine: 0 is every core
constexpr int kMaxThreads = 1024;
constexpr const char* kThreadsHelp = "worker threads, 1..1024 (default 0: every core)";

struct RunnerOptions {
  int threads = 0;  // 0: every core
  bool quiet = false;
  bool accept_changed_model = false;
};

struct RunOptions {
  std::string experiment;
  std::string out;
  RunnerOptions runner;
  ExperimentOverrides overrides;
  bool force = false;
};

// Ctrl-C asks the running experiment to stop at its next generation boundary
experiment::StopSource interrupt;

extern "C" void OnInterrupt(int /*signal*/) { interrupt.RequestStop(); }

// runs the folder's unfinished runs with the terminal's progress; throws Interrupted on Ctrl-C
void RunFolder(experiment::OutputFolder& folder, const RunnerOptions& o, eval::Evaluator* evaluator) {
  ProgressObserver progress(folder.experiment(), o.quiet);
  interrupt.Reset();
  const auto previous = std::signal(SIGINT, OnInterrupt);
  experiment::RunOptions options;
  options.accept_changed_model = o.accept_changed_model;
  const experiment::ExperimentSummary summary =
      evaluator != nullptr ? folder.Run(*evaluator, progress, interrupt.token(), options)
                           : experiment::RunLocally(folder, o.threads, progress, interrupt.token(), options);
  std::signal(SIGINT, previous);
  if (summary.stopped) throw Interrupted();
}

// "# individual: ..." header and program text of each individual
std::string FormatIndividuals(const evo::Population& population, int run, int generation) {
  std::string out;
  for (std::size_t i = 0; i < population.size(); ++i) {
    const evo::Individual& ind = population[i];
    out += fmt::format(
        "# individual: run {} generation {} slot {} id {} fitness {:.17g} origin {} made in generation {} "
        "parents {} {}\n",
        run, generation, i, ind.id, ind.fitness, evo::OriginName(ind.origin), ind.generation, ind.parent1, ind.parent2);
    out += vm::FormatProgram(ind.program);
  }
  return out;
}

// under mpirun, the evaluator rank 0 hands out work with; a worker serves rank 0 until it says
// stop (null); a process alone gets null
std::unique_ptr<eval::Evaluator> Distribute(const eval::MpiSession& mpi, const config::Experiment& e, int threads) {
  return mpi.Distribute(config::FormatExperiment(e), e.robot,
                        {.controller = e.controller, .simulation = e.simulation, .fitness = e.fitness}, threads);
}

void Run(const RunOptions& o, const eval::MpiSession& mpi) {
  const config::Experiment e = o.overrides.Load(o.experiment);
  if (mpi.worker()) {
    Distribute(mpi, e, o.runner.threads);
    return;
  }
  const std::string out = o.out.empty() ? (fs::path("out") / e.name).string() : o.out;
  experiment::CheckedImports(e);  // before anything is written
  experiment::OutputFolder folder = experiment::OutputFolder::Create(out, e, o.experiment, o.force);
  const std::unique_ptr<eval::Evaluator> distributed = Distribute(mpi, e, o.runner.threads);
  RunFolder(folder, o.runner, distributed.get());
}

void Resume(const std::string& out, const RunnerOptions& runner, const eval::MpiSession& mpi) {
  if (mpi.worker()) {  // the stored experiment, read only: rank 0 holds the folder
    const store::Store reader = store::Store::Open(out, false);
    Distribute(mpi, config::ParseExperiment(reader.Experiment().resolved, reader.path() + " (stored experiment)"),
               runner.threads);
    return;
  }
  experiment::OutputFolder folder = experiment::OutputFolder::Open(out, true);
  const std::unique_ptr<eval::Evaluator> distributed = Distribute(mpi, folder.experiment(), runner.threads);
  if (folder.finished()) {
    fmt::print("{}: every run is finished; nothing to resume\n", out);
    return;
  }
  RunFolder(folder, runner, distributed.get());
}

void Status(const std::string& out, bool json) {
  const store::Store store = store::Store::Open(out, false);
  nlohmann::json runs = nlohmann::json::array();
  for (const store::RunRecord& r : store.Runs()) {
    if (json) {
      runs.push_back({{"run", r.run},
                      {"generation", r.generation},
                      {"generations", r.generations},
                      {"best_fitness", r.best_fitness},
                      {"digest", r.digest},
                      {"finished", r.finished},
                      {"evaluations", r.evaluations},
                      {"cache_hits", r.cache_hits}});
    } else if (r.generation < 0) {
      fmt::print("run {}: not started\n", r.run);
    } else {
      fmt::print("run {}: generation {}/{}{}, best fitness {:.6f}, digest {}\n", r.run, r.generation, r.generations,
                 r.finished ? " (finished)" : "", r.best_fitness, r.digest);
    }
  }
  if (json) fmt::print("{}\n", JsonText(nlohmann::json{{"runs", runs}}));
}

struct ExportOptions {
  std::string dir;  // an output folder, or (with --format c) a program file
  bool best = false;
  bool population = false;
  std::optional<int> run;
  std::optional<int> generation;
  std::string format = "text";
  std::string experiment;  // for a program file: the experiment whose robot and controller it runs on
  std::string out;         // --format c: the source file; its header goes beside it
};

// a C identifier from a file stem: other characters become '_'
std::string CNameOf(const std::filesystem::path& out) {
  std::string name = out.stem().string();
  for (char& c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0) c = '_';
  }
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0])) != 0) name = "c_" + name;
  return name;
}

// one program as a C controller for the experiment's robot: NAME.c and NAME.h
void ExportAsC(const vm::Program& program, const config::Experiment& e, std::vector<std::string> provenance,
               const std::string& out) {
  const sim::Robot robot = sim::Robot::Load(e.robot);
  exporter::CExportDef def = exporter::DescribeRobot(robot, e.controller);
  const std::filesystem::path source = out.empty() ? "controller.c" : out;
  if (source.extension() != ".c") throw InputError(fmt::format("--out {}: the C source must end in .c", out));
  def.name = CNameOf(source);
  provenance.push_back(fmt::format("robot {} ({}), fitness function {}", robot.name(), e.robot.model,
                                   sim::FitnessName(e.fitness.function)));
  def.provenance = std::move(provenance);
  const exporter::CController c = exporter::ExportC(program, def);
  const std::filesystem::path header = source.parent_path() / c.header_name;
  WriteTextFile(header.string(), c.header);
  WriteTextFile(source.string(), c.source);
  fmt::print("wrote {} and {}: {}_init, {}_step every {} s ({} sensors, {} actuators; docs/export.md)\n",
             source.string(), header.string(), def.name, def.name, def.timestep, def.sensors.size(),
             def.actuators.size());
}

void Export(const ExportOptions& o) {
  if (o.format == "c" && !std::filesystem::is_directory(o.dir)) {
    // a program file on the robot of --experiment
    if (o.experiment.empty()) throw InputError(fmt::format("{}: a program file needs --experiment EXP", o.dir));
    if (o.population || o.run || o.generation) {
      throw InputError("--population, --run and --generation choose programs of an output folder, not of a file");
    }
    const config::Experiment e = config::LoadExperiment(o.experiment);
    const vm::Program program = vm::LoadProgramFile(o.dir, e.controller);
    try {
      vm::Decode(program, e.controller);  // the experiment's language allows every line
    } catch (const InputError& error) {
      throw InputError(fmt::format("{}: {} of {}", o.dir, error.what(), o.experiment));
    }
    ExportAsC(program, e, {fmt::format("program {}, experiment \"{}\" ({})", o.dir, e.name, o.experiment)}, o.out);
    return;
  }
  if (!o.experiment.empty()) throw InputError("--experiment is for a program file; an output folder has its own");
  const experiment::OutputFolder folder = experiment::OutputFolder::Open(o.dir, false);
  if (o.format == "c") {
    if (o.population) throw InputError("--format c exports one program: --best (of all runs, or of --run)");
    const std::optional<experiment::Found> found = folder.Best(o.run, o.generation);
    if (!found) throw InputError(fmt::format("{}: no stored population yet", o.dir));
    const evo::Individual& best = found->individual;
    ExportAsC(best.program, folder.experiment(),
              {fmt::format("experiment \"{}\" in {}: run {}, generation {}, individual {}, fitness {:.17g}",
                           folder.experiment().name, o.dir, found->run, found->generation, best.id, best.fitness)},
              o.out);
    return;
  }
  if (!o.out.empty()) throw InputError("--out is for --format c; text goes to standard output");
  if (o.best || (!o.population && !o.run)) {
    const std::optional<experiment::Found> found = folder.Best(o.run, o.generation);
    if (!found) throw InputError(fmt::format("{}: no stored population yet", o.dir));
    const evo::Individual& best = found->individual;
    fmt::print(
        "# sigel best program of {}: run {}, generation {}, individual {}, fitness {:.17g}, made in generation "
        "{} by {}, parents {} {}\n",
        o.dir, found->run, found->generation, best.id, best.fitness, best.generation, evo::OriginName(best.origin),
        best.parent1, best.parent2);
    fmt::print("{}", vm::FormatProgram(best.program));
    return;
  }
  const std::vector<store::RunRecord> runs = folder.Runs();
  if (o.run && (*o.run < 0 || *o.run >= static_cast<int>(runs.size()))) {
    throw InputError(fmt::format("--run {}: {} has runs 0..{}", *o.run, o.dir, runs.size() - 1));
  }
  for (const store::RunRecord& r : runs) {
    if (r.generation < 0 || (o.run && r.run != *o.run)) continue;
    const int g = o.generation.value_or(r.generation);
    fmt::print("{}", FormatIndividuals(folder.Population(r.run, g), r.run, g));
  }
}

}  // namespace

void AddRunCommands(CLI::App& app, const eval::MpiSession& mpi) {
  auto run = std::make_shared<RunOptions>();
  CLI::App* run_cmd = app.add_subcommand("run", "run every run of an experiment into an output folder");
  run_cmd->add_option("experiment", run->experiment, "experiment file (TOML)")->required();
  run_cmd->add_option("--out", run->out, "output folder (default out/NAME)");
  run_cmd->add_option("--threads", run->runner.threads, kThreadsHelp)->check(CLI::Range(0, kMaxThreads));
  run->overrides.AddTo(*run_cmd);
  run_cmd->add_flag("--force", run->force, "replace the results already in the output folder");
  run_cmd->add_flag("--quiet", run->runner.quiet, "no progress output");
  run_cmd->callback([run, &mpi] { Run(*run, mpi); });

  auto resume_dir = std::make_shared<std::string>();
  auto resume = std::make_shared<RunnerOptions>();
  CLI::App* resume_cmd = app.add_subcommand("resume", "continue every unfinished run of an output folder");
  resume_cmd->add_option("dir", *resume_dir, "output folder of sigel run")->required();
  resume_cmd->add_option("--threads", resume->threads, kThreadsHelp)->check(CLI::Range(0, kMaxThreads));
  resume_cmd->add_flag("--quiet", resume->quiet, "no progress output");
  resume_cmd->add_flag("--accept-changed-model", resume->accept_changed_model,
                       "go on although the robot model or the imported programs changed since the runs started");
  resume_cmd->callback([resume_dir, resume, &mpi] { Resume(*resume_dir, *resume, mpi); });

  auto status_dir = std::make_shared<std::string>();
  auto status_json = std::make_shared<bool>(false);
  CLI::App* status_cmd = app.add_subcommand("status", "per run: generation reached, best fitness, population digest");
  status_cmd->add_option("dir", *status_dir, "output folder of sigel run")->required();
  status_cmd->add_flag("--json", *status_json, "print JSON");
  status_cmd->callback([status_dir, status_json] { Status(*status_dir, *status_json); });

  auto ex = std::make_shared<ExportOptions>();
  CLI::App* export_cmd = app.add_subcommand(
      "export", "print programs of an output folder (default: --best), or write one as a C controller (--format c)");
  export_cmd->add_option("source", ex->dir, "output folder of sigel run (or, with --format c, a program file)")
      ->required();
  export_cmd->add_flag("--best", ex->best, "the best program of all runs (or of --run)");
  export_cmd->add_flag("--population", ex->population, "every individual of the latest (or --generation) population");
  export_cmd->add_option("--run", ex->run, "only this run (0..runs - 1)")->check(CLI::Range(0, 10000));
  export_cmd->add_option("--generation", ex->generation, "the population after this generation (0..)")
      ->check(CLI::Range(0, 10'000'000));
  export_cmd->add_option("--format", ex->format, "text (SIGEL-style lines with a header) or c (docs/export.md)")
      ->check(CLI::IsMember({"text", "c"}))
      ->capture_default_str();
  export_cmd->add_option("--out", ex->out,
                         "--format c: the C source to write, its header beside (default controller.c)");
  export_cmd->add_option("--experiment", ex->experiment, "--format c of a program file: the experiment it runs in");
  export_cmd->callback([ex] { Export(*ex); });

  CLI::App* keys_cmd = app.add_subcommand("keys", "the keys of an experiment file: type, default, range, meaning");
  keys_cmd->callback([] { fmt::print("{}", config::KeysMarkdown()); });
}

}  // namespace sigel::app
