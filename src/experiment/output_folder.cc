#include "sigel/experiment/output_folder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/hash.h"
#include "sigel/common/text_file.h"
#include "sigel/eval/cached_evaluator.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/experiment/run_set.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_binary.h"
#include "sigel/vm/program_text.h"

namespace sigel::experiment {

namespace fs = std::filesystem;

namespace {

// the resolved experiment beside the database, for sigel eval --experiment
void WriteResolved(const std::string& dir, const std::string& source, const std::string& resolved) {
  WriteTextFile((fs::path(dir) / "experiment.toml").string(),
                fmt::format("# as resolved by sigel run from {}\n{}", source, resolved));
}

// The folder notes what its runs started with (a hash under `key` in the store's meta table) and
// refuses to go on with something else unless told to; `what` describes it for the message.
void CheckUnchanged(store::Store& store, const std::string& dir, const std::string& key, const std::string& value,
                    bool accept, const std::function<std::string()>& what) {
  const std::optional<std::string> stored = store.Meta(key);
  if (stored == value) return;
  if (stored && !accept) {
    throw InputError(
        fmt::format("{} (hash {}, the folder started with {}); to go on with it anyway: sigel resume {} "
                    "--accept-changed-model",
                    what(), value, *stored, dir));
  }
  store.SetMeta(key, value);
}

std::string Hex(std::uint64_t h) { return fmt::format("{:016x}", h); }

}  // namespace

OutputFolder::OutputFolder(std::string dir, config::Experiment e, store::Store store)
    : dir_(std::move(dir)), experiment_(std::move(e)), store_(std::move(store)) {}

OutputFolder::OutputFolder(OutputFolder&&) noexcept = default;
OutputFolder& OutputFolder::operator=(OutputFolder&&) noexcept = default;
OutputFolder::~OutputFolder() = default;

OutputFolder OutputFolder::Create(const std::string& dir, const config::Experiment& e, const std::string& source,
                                  bool replace) {
  const std::string resolved = config::FormatExperiment(e);
  std::vector<store::RunRecord> runs;
  for (int r = 0; r < e.runs; ++r) {
    store::RunRecord record;
    record.run = r;
    record.seed = evo::RunSeed(e.seed, r);
    record.generations = e.evolution.generations;
    runs.push_back(record);
  }
  // sigel writes experiment.toml beside its database: a file of that name in a folder without one
  // is the user's, and stays unless replaced on purpose
  const fs::path beside = fs::path(dir) / "experiment.toml";
  if (!replace && fs::exists(fs::symlink_status(beside)) && !fs::exists(fs::path(dir) / "sigel.db")) {
    throw InputError(fmt::format(
        "{}: exists and was not written by sigel run (no database beside it); choose another --out or add --force to "
        "replace it",
        beside.string()));
  }
  store::Store store =
      store::Store::Create(dir, {e.name, fs::absolute(source).string(), ReadTextFile(source), resolved}, runs, replace);
  WriteResolved(dir, source, resolved);
  return OutputFolder(dir, e, std::move(store));
}

OutputFolder OutputFolder::Open(const std::string& dir, bool write) {
  store::Store store = store::Store::Open(dir, write);
  const store::ExperimentRecord record = store.Experiment();
  config::Experiment e = config::ParseExperiment(record.resolved, store.path() + " (stored experiment)");
  // a run killed right after creating its database had not written it yet
  if (write && !fs::exists(fs::path(dir) / "experiment.toml")) WriteResolved(dir, record.source_path, record.resolved);
  return OutputFolder(dir, std::move(e), std::move(store));
}

bool OutputFolder::finished() const {
  const std::vector<store::RunRecord> runs = store_.Runs();
  return std::all_of(runs.begin(), runs.end(), [](const store::RunRecord& r) { return r.finished; });
}

ExperimentSummary OutputFolder::Run(const RunOptions& options, Observer& observer, StopToken stop) {
  const config::Experiment& e = experiment_;
  const std::vector<store::RunRecord> runs = store_.Runs();
  int remaining = 0;
  for (const store::RunRecord& r : runs) {
    if (!r.finished) remaining += r.generations - r.generation;
  }
  std::optional<sim::Robot> robot;
  std::unique_ptr<eval::ThreadEvaluator> threads;
  std::string robot_name = e.robot.model;
  if (options.evaluator == nullptr) {
    robot.emplace(sim::Robot::Load(e.robot, e.simulation.timestep));
    robot_name = robot->name();
    threads = std::make_unique<eval::ThreadEvaluator>(eval::EvalSetup{&*robot, e.controller, e.simulation, e.fitness},
                                                      options.threads);
  }
  {
    // the model the runs evolve on: the workers' (MPI) are the same file, loaded the same way
    std::optional<sim::Robot> loaded;
    const sim::Robot& r = robot ? *robot : loaded.emplace(sim::Robot::Load(e.robot, e.simulation.timestep));
    const std::string file = Hex(Fnv1a64(ReadTextFile(r.path())));
    const std::optional<std::string> stored_file = store_.Meta("model_file_hash");
    CheckUnchanged(store_, dir_, "model_hash", Hex(r.ContentHash()), options.accept_changed_model, [&] {
      return fmt::format("{}: the robot model differs from the one {} started with: {}", r.path(), dir_,
                         stored_file && *stored_file != file
                             ? "the file itself changed"
                             : "a file it includes, a mesh or sigel's preparation of the model changed");
    });
    store_.SetMeta("model_file_hash", file);
  }
  eval::Evaluator& evaluator = options.evaluator != nullptr ? *options.evaluator : *threads;
  observer.ExperimentStarted({e.name, dir_, robot_name, e.runs, e.evolution.generations, e.evolution.population,
                              e.simulation.duration, evaluator.workers(), remaining,
                              robot ? sim::DescribeSettle(robot->settle()) : "", robot && robot->settle().warning()});

  const auto began = std::chrono::steady_clock::now();
  ExperimentSummary summary;
  // every unfinished run, from its checkpoint or new, each with its own cache
  std::vector<store::RunRecord> records;
  std::vector<std::unique_ptr<evo::Evolution>> evolutions;
  std::vector<int> from;
  RunSet set(evaluator);
  std::vector<vm::Program> imported;
  bool imports_loaded = false;
  for (const store::RunRecord& record : runs) {
    if (record.finished) continue;
    std::optional<evo::EvolutionState> checkpoint = store_.LatestCheckpoint(record.run);
    if (checkpoint) {
      evolutions.push_back(std::make_unique<evo::Evolution>(e.evolution, e.controller.language, *checkpoint));
    } else {
      if (!imports_loaded) {
        imported = CheckedImports(e);
        imports_loaded = true;
        // a run that starts later (after an interruption) must get the same imports
        std::uint64_t h = kFnvOffset;
        for (const vm::Program& p : imported) h = Fnv1a64(vm::EncodeProgram(p), h);
        CheckUnchanged(store_, dir_, "imports_hash", Hex(h), options.accept_changed_model, [&] {
          return fmt::format(
              "init.import = \"{}\": the imported programs differ from those the first runs of {} "
              "started with",
              e.init.import, dir_);
        });
      }
      const int import_count = static_cast<int>(std::lround(e.init.import_fraction * e.evolution.population));
      evolutions.push_back(
          std::make_unique<evo::Evolution>(e.evolution, e.controller.language, record.seed, imported, import_count));
    }
    const std::size_t lane =
        set.Add(*evolutions.back(), e.evolution.generations, e.controller, static_cast<std::size_t>(e.cache_entries));
    // a resumed run first relearns what it had evaluated
    if (checkpoint && e.cache_entries > 0) {
      for (const evo::Individual& ind : store_.Individuals(record.run)) {
        if (!ind.evaluated || ind.origin == evo::Origin::kReproduction) continue;
        sim::EpisodeResult known;
        known.fitness = ind.fitness;
        set.cache(lane).Remember(ind.program, known);
      }
    }
    records.push_back(record);
    from.push_back(checkpoint ? checkpoint->generation : -1);
  }

  std::vector<std::int64_t> hits_before(records.size(), 0);
  RunSet::Callbacks callbacks;
  callbacks.start = [&](std::size_t lane) {
    if (stop.stop_requested()) return false;
    observer.RunStarted(records[lane].run, from[lane]);
    return true;
  };
  callbacks.evaluation = [&](std::size_t lane, const eval::EvalOutcome& outcome) {
    observer.EvaluationDone(records[lane].run, outcome.id, outcome.result);
  };
  callbacks.generation = [&](std::size_t lane, evo::GenerationStats s) {
    const evo::Evolution& evolution = *evolutions[lane];
    const std::int64_t hits = set.cache(lane).hits();
    s.cache_hits = hits - hits_before[lane];
    hits_before[lane] = hits;
    const bool done = s.generation >= e.evolution.generations;
    store_.SaveGeneration(records[lane].run, s, evolution.created(), evolution.State(), evolution.Best(),
                          evolution.Digest(), done);
    summary.evaluations += s.evaluations;
    summary.cache_hits += s.cache_hits;
    summary.busy_seconds += s.busy_seconds;
    observer.GenerationDone(records[lane].run, s);
    if (done) {
      store::RunRecord r = records[lane];
      r.generation = evolution.generation();
      r.best_fitness = evolution.Best().fitness;
      r.digest = evolution.Digest();
      r.finished = true;
      observer.RunFinished(r);
    }
    return !stop.stop_requested();
  };
  set.Play(callbacks, options.side_by_side ? 0 : 1);

  for (std::size_t lane = 0; lane < records.size(); ++lane) {
    if (evolutions[lane]->generation() >= e.evolution.generations) continue;
    summary.stopped = true;
    summary.stopped_run = records[lane].run;
    summary.stopped_generation = evolutions[lane]->generation();
    break;
  }
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  summary.runs = store_.Runs();
  observer.ExperimentFinished(summary);
  return summary;
}

std::optional<Found> OutputFolder::Best(std::optional<int> run, std::optional<int> generation) const {
  const std::vector<store::RunRecord> runs = store_.Runs();
  if (run && (*run < 0 || *run >= static_cast<int>(runs.size()))) {
    if (runs.empty()) throw InputError(fmt::format("--run {}: {} holds no runs yet", *run, dir_));
    throw InputError(fmt::format("--run {}: {} has runs 0..{}", *run, dir_, runs.size() - 1));
  }
  std::optional<Found> best;
  for (const store::RunRecord& r : runs) {
    if (r.generation < 0 || (run && r.run != *run)) continue;
    const int g = generation.value_or(r.generation);
    for (evo::Individual& ind : store_.PopulationAt(r.run, g)) {
      if (!best || ind.fitness > best->individual.fitness) best = Found{r.run, g, std::move(ind)};
    }
  }
  return best;
}

std::vector<vm::Program> CheckedImports(const config::Experiment& e) {
  if (e.init.import_fraction <= 0.0) return {};
  std::vector<vm::Program> programs = ImportPrograms(e.init.import, e.controller);
  for (std::size_t i = 0; i < programs.size(); ++i) {
    try {
      vm::Decode(programs[i], e.controller);
    } catch (const InputError& error) {
      throw InputError(fmt::format("init.import: {}: program {}: {}", e.init.import, i + 1, error.what()));
    }
  }
  return programs;
}

std::vector<vm::Program> ImportPrograms(const std::string& path, const vm::ControllerDef& controller) {
  std::vector<vm::Program> programs;
  if (!fs::exists(path)) throw InputError(fmt::format("init.import: {}: no such file or folder", path));
  if (!fs::is_directory(path)) {
    return vm::LoadProgramsFile(path, controller);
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
  for (const std::string& f : files) {
    for (vm::Program& p : vm::LoadProgramsFile(f, controller)) programs.push_back(std::move(p));
  }
  if (programs.empty()) throw InputError(fmt::format("init.import: {}: the folder holds no program files", path));
  return programs;
}

}  // namespace sigel::experiment
