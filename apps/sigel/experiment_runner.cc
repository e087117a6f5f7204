#include "apps/sigel/experiment_runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/sigel/commands.h"
#include "sigel/common/error.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_text.h"

namespace sigel::app {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t interrupted = 0;

extern "C" void OnInterrupt(int /*signal*/) { interrupted = 1; }

// a progress bar on a terminal, plain lines otherwise
class Progress {
 public:
  Progress(int total_generations, bool quiet)
      : total_(total_generations), tty_(::isatty(STDERR_FILENO) != 0), quiet_(quiet) {}

  void Update(int run, int runs, int generations, const evo::GenerationStats& s) {
    ++done_;
    evaluations_ += s.evaluations;
    wall_ += s.wall_seconds;
    busy_ += s.busy_seconds;
    if (quiet_) return;
    const double rate = wall_ > 0.0 ? static_cast<double>(evaluations_) / wall_ : 0.0;
    const double eta = done_ > 0 ? wall_ / done_ * (total_ - done_) : 0.0;
    if (tty_) {
      constexpr int kWidth = 24;
      const int filled = total_ > 0 ? std::min(kWidth, done_ * kWidth / total_) : kWidth;
      fmt::print(stderr, "\rrun {}/{} gen {:>4}/{} [{:<{}}] best {:.4f} mean {:.4f}  {:.1f} eval/s  ETA {}   ", run + 1,
                 runs, s.generation, generations, std::string(static_cast<std::size_t>(filled), '#'), kWidth, s.best,
                 s.mean, rate, Duration(eta));
      if (done_ == total_) fmt::print(stderr, "\n");
    } else {
      fmt::print(
          "run {} generation {}/{}: best {:.6f} mean {:.6f} worst {:.6f}, {} evaluations, {:.1f} eval/s, "
          "ETA {}\n",
          run, s.generation, generations, s.best, s.mean, s.worst, s.evaluations, rate, Duration(eta));
      std::fflush(stdout);
    }
  }

  static std::string Duration(double seconds) {
    const auto s = static_cast<long>(std::lround(seconds));
    if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60);
    if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
    return fmt::format("{}s", s);
  }

  double wall() const { return wall_; }
  double busy() const { return busy_; }
  std::int64_t evaluations() const { return evaluations_; }

 private:
  int total_;
  bool tty_;
  bool quiet_;
  int done_ = 0;
  std::int64_t evaluations_ = 0;
  double wall_ = 0.0;
  double busy_ = 0.0;
};

}  // namespace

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

std::vector<vm::Program> ImportPrograms(const std::string& path) {
  std::vector<vm::Program> programs;
  if (!fs::exists(path)) throw InputError(fmt::format("init.import: {}: no such file or folder", path));
  if (!fs::is_directory(path)) {
    programs.push_back(vm::LoadProgramFile(path));
    return programs;
  }
  if (fs::exists(fs::path(path) / "sigel.db")) {
    const store::Store source = store::Store::Open(path, false);
    evo::Population all;
    for (const store::RunRecord& run : source.Runs()) {
      if (run.generation < 0) continue;
      for (evo::Individual& ind : source.PopulationAt(run.run, -1)) all.push_back(std::move(ind));
    }
    std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.fitness > b.fitness; });
    for (evo::Individual& ind : all) programs.push_back(std::move(ind.program));
    if (programs.empty()) throw InputError(fmt::format("init.import: {}: holds no stored population yet", path));
    return programs;
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(path)) {
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) programs.push_back(vm::LoadProgramFile(f));
  if (programs.empty()) throw InputError(fmt::format("init.import: {}: the folder holds no program files", path));
  return programs;
}

bool RunExperiment(const config::Experiment& e, store::Store& store, const std::string& out, const RunnerOptions& o,
                   eval::Evaluator* external) {
  const std::vector<store::RunRecord> runs = store.Runs();
  int remaining = 0;
  for (const store::RunRecord& r : runs) {
    if (!r.finished) remaining += r.generations - r.generation;
  }
  std::optional<sim::Robot> robot;
  std::unique_ptr<eval::ThreadEvaluator> threads;
  if (external == nullptr) {
    robot.emplace(sim::Robot::Load(e.robot, e.simulation.timestep));
    threads = std::make_unique<eval::ThreadEvaluator>(eval::EvalSetup{&*robot, e.controller, e.simulation, e.fitness},
                                                      o.threads);
  }
  eval::Evaluator& evaluator = external != nullptr ? *external : *threads;
  fmt::print("experiment {}: {} run(s) x {} generations, population {}, robot {}, {} s episodes, {} workers -> {}\n",
             e.name, e.runs, e.evolution.generations, e.evolution.population, e.robot.model, e.simulation.duration,
             evaluator.workers(), out);
  if (robot) PrintStart(*robot);
  std::fflush(stdout);

  interrupted = 0;
  const auto previous = std::signal(SIGINT, OnInterrupt);
  Progress progress(remaining, o.quiet);
  std::vector<store::RunRecord> done;
  bool stopped = false;
  std::vector<vm::Program> imported;
  bool imports_loaded = false;
  for (const store::RunRecord& record : runs) {
    if (record.finished) {
      done.push_back(record);
      continue;
    }
    std::optional<evo::EvolutionState> checkpoint = store.LatestCheckpoint(record.run);
    std::optional<evo::Evolution> evolution;
    if (checkpoint) {
      evolution.emplace(e.evolution, e.controller.language, *checkpoint);
    } else {
      if (!imports_loaded) {
        imported = CheckedImports(e);
        imports_loaded = true;
      }
      const int import_count = static_cast<int>(std::lround(e.init.import_fraction * e.evolution.population));
      evolution.emplace(e.evolution, e.controller.language, record.seed, imported, import_count);
    }
    auto save = [&](const evo::GenerationStats& s) {
      const bool finished = s.generation >= e.evolution.generations;
      store.SaveGeneration(record.run, s, evolution->created(), evolution->State(), evolution->Best(),
                           evolution->Digest(), finished);
      progress.Update(record.run, e.runs, e.evolution.generations, s);
    };
    if (!checkpoint) save(evolution->EvaluatePopulation(evaluator));
    while (evolution->generation() < e.evolution.generations && interrupted == 0) {
      save(evolution->RunGeneration(evaluator));
    }
    if (interrupted != 0 && evolution->generation() < e.evolution.generations) {
      stopped = true;
      fmt::print(
          "\nstopped after generation {} of run {}: everything up to it is stored.\n"
          "continue with: sigel resume {}\n",
          evolution->generation(), record.run, out);
      break;
    }
    store::RunRecord r = record;
    r.generation = evolution->generation();
    r.best_fitness = evolution->Best().fitness;
    r.digest = evolution->Digest();
    r.finished = true;
    done.push_back(r);
  }
  std::signal(SIGINT, previous);
  if (stopped) return false;

  const double wall = progress.wall();
  fmt::print("done in {}: {} evaluations, {:.1f} evaluations/s; {:.2f}% of the time outside evaluation\n",
             Progress::Duration(wall), progress.evaluations(),
             wall > 0 ? static_cast<double>(progress.evaluations()) / wall : 0.0,
             wall > 0 ? 100.0 * progress.busy() / wall : 0.0);
  for (const store::RunRecord& r : done) {
    fmt::print("run {}: best {} {:.4f}{} (digest {})\n", r.run, sim::FitnessName(e.fitness.function), r.best_fitness,
               e.fitness.function == sim::FitnessFunction::kAdaptive ? "" : " m/s", r.digest);
  }
  fmt::print(
      "look at the result:\n  sigel status {0}\n  sigel export {0} --best > best.txt\n"
      "  sigel eval {1} best.txt --experiment {0}/experiment.toml --trajectory walk.json\n",
      out, e.robot.model);
  return true;
}

}  // namespace sigel::app
