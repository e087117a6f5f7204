// sigel run, status, export: whole experiments on the local threads backend.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/sigel/commands.h"
#include "apps/sigel/run_files.h"
#include "sigel/common/error.h"
#include "sigel/config/experiment.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_text.h"

namespace sigel::app {

namespace fs = std::filesystem;

namespace {

struct RunOptions {
  std::string experiment;
  std::string out;
  int threads = 0;
  std::optional<int> runs;
  std::optional<int> generations;
  std::optional<int> population;
  std::optional<double> duration;
  std::optional<std::uint64_t> seed;
  bool force = false;
  bool quiet = false;
};

// a progress bar on a terminal, plain lines otherwise
class Progress {
 public:
  Progress(int runs, int generations, bool quiet)
      : runs_(runs), generations_(generations), tty_(::isatty(STDERR_FILENO) != 0), quiet_(quiet) {}

  void Update(int run, const evo::GenerationStats& s, std::int64_t evaluations, double wall) {
    if (quiet_) return;
    const double rate = wall > 0.0 ? static_cast<double>(evaluations) / wall : 0.0;
    const int done = run * (generations_ + 1) + s.generation + 1;
    const int total = runs_ * (generations_ + 1);
    const double eta = done > 0 ? wall / done * (total - done) : 0.0;
    if (tty_) {
      constexpr int kWidth = 24;
      const int filled = total > 0 ? done * kWidth / total : kWidth;
      fmt::print(stderr, "\rrun {}/{} gen {:>4}/{} [{:<{}}] best {:.4f} mean {:.4f}  {:.1f} eval/s  ETA {}   ", run + 1,
                 runs_, s.generation, generations_, std::string(static_cast<std::size_t>(filled), '#'), kWidth, s.best,
                 s.mean, rate, Duration(eta));
      if (done == total) fmt::print(stderr, "\n");
    } else {
      fmt::print(
          "run {} generation {}/{}: best {:.6f} mean {:.6f} worst {:.6f}, {} evaluations, {:.1f} eval/s, "
          "ETA {}\n",
          run, s.generation, generations_, s.best, s.mean, s.worst, s.evaluations, rate, Duration(eta));
      std::fflush(stdout);
    }
  }

  static std::string Duration(double seconds) {
    const auto s = static_cast<long>(std::lround(seconds));
    if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60);
    if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
    return fmt::format("{}s", s);
  }

 private:
  int runs_;
  int generations_;
  bool tty_;
  bool quiet_;
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// imported programs must be ones the experiment's language can run
std::vector<vm::Program> CheckedImports(const config::Experiment& e) {
  if (e.init.import_fraction <= 0.0) return {};
  std::vector<vm::Program> programs = ImportPrograms(e.init.import);
  for (std::size_t i = 0; i < programs.size(); ++i) {
    try {
      vm::Decode(programs[i], e.controller);
    } catch (const InputError& error) {
      throw InputError(fmt::format("init.import: {}: program {}: {}", e.init.import, i + 1, error.what()));
    }
  }
  return programs;
}

void RunExperiment(const RunOptions& o) {
  config::Experiment e = config::LoadExperiment(o.experiment);
  if (o.runs) e.runs = *o.runs;
  if (o.generations) e.evolution.generations = *o.generations;
  if (o.population) e.evolution.population = *o.population;
  if (o.duration) e.simulation.duration = *o.duration;
  if (o.seed) e.seed = *o.seed;
  config::Validate(e, o.experiment + " with the command-line overrides");
  if (e.runs < 1) throw InputError("--runs must be at least 1");

  const std::string out = o.out.empty() ? (fs::path("out") / e.name).string() : o.out;
  if (fs::exists(fs::path(out) / "experiment.toml") && !o.force) {
    throw InputError(
        fmt::format("{}: already holds an experiment's results; choose another --out or add --force", out));
  }
  if (o.force && fs::exists(out)) {
    for (const auto& entry : fs::directory_iterator(out)) {
      if (entry.path().filename().string().rfind("run-", 0) == 0) fs::remove_all(entry.path());
    }
  }
  fs::create_directories(out);
  WriteFileAtomically((fs::path(out) / "experiment.toml").string(), ReadText(o.experiment));

  const sim::Robot robot = sim::Robot::Load(e.robot, e.simulation.timestep);
  const std::vector<vm::Program> imported = CheckedImports(e);
  const int import_count = static_cast<int>(std::lround(e.init.import_fraction * e.evolution.population));
  const eval::EvalSetup setup{&robot, e.controller, e.simulation, e.fitness};
  eval::ThreadEvaluator evaluator(setup, o.threads);
  fmt::print("experiment {}: {} run(s) x {} generations, population {}, robot {}, {} s episodes, {} threads -> {}\n",
             e.name, e.runs, e.evolution.generations, e.evolution.population, robot.name(), e.simulation.duration,
             evaluator.workers(), out);
  std::fflush(stdout);

  Progress progress(e.runs, e.evolution.generations, o.quiet);
  const auto start = std::chrono::steady_clock::now();
  std::int64_t all_evaluations = 0;
  std::vector<RunStatus> finished;
  for (int run = 0; run < e.runs; ++run) {
    const std::string dir = RunDir(out, run);
    fs::create_directories(dir);
    evo::Evolution evolution(e.evolution, e.controller.language, evo::RunSeed(e.seed, run), imported, import_count);
    std::string stats_csv = StatsHeader();
    RunStatus status;
    status.run = run;
    status.generations = e.evolution.generations;
    auto save = [&](const evo::GenerationStats& s) {
      stats_csv += StatsLine(s);
      status.generation = s.generation;
      status.best_fitness = evolution.Best().fitness;
      status.digest = evolution.Digest();
      status.evaluations += s.evaluations;
      status.wall_seconds += s.wall_seconds;
      status.busy_seconds += s.busy_seconds;
      status.finished = s.generation == e.evolution.generations;
      WriteFileAtomically((fs::path(dir) / "population.txt").string(),
                          FormatPopulation(evolution.population(), run, s.generation));
      WriteFileAtomically((fs::path(dir) / "stats.csv").string(), stats_csv);
      WriteStatus((fs::path(dir) / "status.json").string(), status);
      all_evaluations += s.evaluations;
      progress.Update(run, s, all_evaluations,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    };
    save(evolution.EvaluatePopulation(evaluator));
    for (int g = 1; g <= e.evolution.generations; ++g) save(evolution.RunGeneration(evaluator));
    finished.push_back(status);
  }

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double busy = 0.0;
  for (const RunStatus& s : finished) busy += s.busy_seconds;
  fmt::print("done in {}: {} evaluations, {:.1f} evaluations/s; {:.2f}% of the time outside evaluation\n",
             Progress::Duration(wall), all_evaluations, static_cast<double>(all_evaluations) / wall,
             100.0 * busy / wall);
  for (const RunStatus& s : finished) {
    fmt::print("run {}: best {} {:.4f}{} (digest {})\n", s.run, sim::FitnessName(e.fitness.function), s.best_fitness,
               e.fitness.function == sim::FitnessFunction::kAdaptive ? "" : " m/s", s.digest);
  }
  fmt::print(
      "look at the result:\n  sigel status {0}\n  sigel export {0} --best > best.txt\n"
      "  sigel eval {1} best.txt --experiment {2} --trajectory walk.json\n",
      out, e.robot.model, o.experiment);
}

void Status(const std::string& out, bool json) {
  nlohmann::json runs = nlohmann::json::array();
  for (int run : ListRuns(out)) {
    const RunStatus s = ReadStatus((fs::path(RunDir(out, run)) / "status.json").string());
    if (json) {
      runs.push_back({{"run", s.run},
                      {"generation", s.generation},
                      {"generations", s.generations},
                      {"best_fitness", s.best_fitness},
                      {"digest", s.digest},
                      {"finished", s.finished}});
    } else {
      fmt::print("run {}: generation {}/{}{}, best fitness {:.6f}, digest {}\n", s.run, s.generation, s.generations,
                 s.finished ? " (finished)" : "", s.best_fitness, s.digest);
    }
  }
  if (json) fmt::print("{}\n", nlohmann::json{{"runs", runs}}.dump());
}

void ExportBest(const std::string& out) {
  std::optional<evo::Individual> best;
  int best_run = 0;
  for (int run : ListRuns(out)) {
    const std::string file = (fs::path(RunDir(out, run)) / "population.txt").string();
    for (const evo::Individual& ind : ParsePopulation(ReadText(file), file)) {
      if (!best || ind.fitness > best->fitness) {
        best = ind;
        best_run = run;
      }
    }
  }
  fmt::print(
      "# sigel best program of {}: run {}, individual {}, fitness {:.17g}, made in generation {} by {}, "
      "parents {} {}\n",
      out, best_run, best->id, best->fitness, best->generation, evo::OriginName(best->origin), best->parent1,
      best->parent2);
  fmt::print("{}", vm::FormatProgram(best->program));
}

}  // namespace

void AddRunCommands(CLI::App& app) {
  auto run = std::make_shared<RunOptions>();
  CLI::App* run_cmd = app.add_subcommand("run", "run every run of an experiment");
  run_cmd->add_option("experiment", run->experiment, "experiment file (TOML)")->required();
  run_cmd->add_option("--out", run->out, "output folder (default out/NAME)");
  run_cmd->add_option("--threads", run->threads, "worker threads (default: every core)");
  run_cmd->add_option("--runs", run->runs, "override: independent runs");
  run_cmd->add_option("--generations", run->generations, "override: generations per run");
  run_cmd->add_option("--population", run->population, "override: population size");
  run_cmd->add_option("--duration", run->duration, "override: simulated seconds per evaluation");
  run_cmd->add_option("--seed", run->seed, "override: the experiment's seed");
  run_cmd->add_flag("--force", run->force, "replace the results already in the output folder");
  run_cmd->add_flag("--quiet", run->quiet, "no progress output");
  run_cmd->callback([run] { RunExperiment(*run); });

  auto status_dir = std::make_shared<std::string>();
  auto status_json = std::make_shared<bool>(false);
  CLI::App* status_cmd = app.add_subcommand("status", "per run: generation reached, best fitness, population digest");
  status_cmd->add_option("dir", *status_dir, "output folder of sigel run")->required();
  status_cmd->add_flag("--json", *status_json, "print JSON");
  status_cmd->callback([status_dir, status_json] { Status(*status_dir, *status_json); });

  auto export_dir = std::make_shared<std::string>();
  auto export_best = std::make_shared<bool>(false);
  CLI::App* export_cmd = app.add_subcommand("export", "print programs of an experiment");
  export_cmd->add_option("dir", *export_dir, "output folder of sigel run")->required();
  export_cmd->add_flag("--best", *export_best, "the best program of all runs")->required();
  export_cmd->callback([export_dir] { ExportBest(*export_dir); });
}

}  // namespace sigel::app
