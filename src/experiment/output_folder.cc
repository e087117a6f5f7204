#include "sigel/experiment/output_folder.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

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

// the parameters in which two experiments differ, as "KEY = A there, B stored" (the first few)
std::string Differences(const config::Experiment& there, const config::Experiment& stored) {
  const auto a = config::ExperimentParameters(there);
  const auto b = config::ExperimentParameters(stored);
  std::vector<std::string> out;
  for (const auto& [key, value] : a) {
    // by name: clang 14 cannot capture a structured binding
    const std::string& name = key;
    const auto it = std::find_if(b.begin(), b.end(), [&name](const auto& kv) { return kv.first == name; });
    const std::string other = it != b.end() ? it->second : "(none)";
    if (value != other) out.push_back(fmt::format("{} = {} there, {} stored", key, value, other));
  }
  if (out.empty()) return "the text differs";
  if (out.size() > 3) {
    out.resize(3);
    out.emplace_back("...");
  }
  return fmt::format("{}", fmt::join(out, "; "));
}

// DIR/experiment.toml is a copy of the experiment stored in the database, which alone is what a
// resume goes on with: an edited copy is refused, saying what changed, instead of being ignored
// without a word (a careful user who edits it expects the edit to count, and it cannot)
void CheckCopyUnchanged(const std::string& dir, const std::string& db, const config::Experiment& stored) {
  const std::string file = (fs::path(dir) / "experiment.toml").string();
  if (!fs::exists(fs::symlink_status(file))) return;  // written again below
  const std::string advice = fmt::format(
      "a resume goes on with the experiment stored in {} only: undo the edit, or delete the file (resume writes it "
      "again); to run the edited experiment, start a new folder: sigel run {} --out NEW_FOLDER",
      db, file);
  std::string changes;
  try {
    const config::Experiment copy = config::ParseExperiment(ReadTextFile(file, "experiment"), file);
    if (config::FormatExperiment(copy) == config::FormatExperiment(stored)) return;
    changes = Differences(copy, stored);
  } catch (const InputError& error) {
    changes = fmt::format("it no longer reads: {}", error.what());
  }
  throw InputError(fmt::format("{}: was edited since the runs started ({}); {}", file, changes, advice));
}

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
  if (write) CheckCopyUnchanged(dir, store.path(), e);
  // a run killed right after creating its database had not written it yet
  if (write && !fs::exists(fs::path(dir) / "experiment.toml")) WriteResolved(dir, record.source_path, record.resolved);
  return OutputFolder(dir, std::move(e), std::move(store));
}

bool OutputFolder::finished() const {
  const std::vector<store::RunRecord> runs = store_.Runs();
  return std::all_of(runs.begin(), runs.end(), [](const store::RunRecord& r) { return r.finished; });
}

ExperimentSummary OutputFolder::Run(eval::Evaluator& evaluator, Observer& observer, StopToken stop,
                                    const RunOptions& options) {
  const config::Experiment& e = experiment_;
  const std::vector<store::RunRecord> runs = store_.Runs();
  int remaining = 0;
  for (const store::RunRecord& r : runs) {
    if (!r.finished) remaining += r.generations - r.generation;
  }
  const sim::Robot* robot = options.robot;
  const std::string robot_name = robot ? robot->name() : e.robot.model;
  {
    // the model the runs evolve on: the workers' (MPI) are the same file, loaded the same way
    std::optional<sim::Robot> loaded;
    const sim::Robot& r = robot ? *robot : loaded.emplace(sim::Robot::Load(e.robot));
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
      const int import_count = config::ImportCount(e);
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

ExperimentSummary RunLocally(OutputFolder& folder, int threads, Observer& observer, StopToken stop,
                             RunOptions options) {
  const config::Experiment& e = folder.experiment();
  const sim::Robot robot = sim::Robot::Load(e.robot);
  eval::ThreadEvaluator evaluator({&robot, e.controller, e.simulation, e.fitness}, threads);
  options.robot = &robot;
  return folder.Run(evaluator, observer, stop, options);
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

namespace {

// the most program lines an import may bring: the bound on a population's memory (config's
// evolution.population x evolution.max_length), so a folder of imports cannot exhaust it either
constexpr std::int64_t kMaxImportedLines = 100'000'000;

// a program to import and where it comes from: program `index` of a program file, or the store's
// individual named by `where`
struct Imported {
  vm::Program program;
  std::string file;
  int index = 0;
  std::string where;
};

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// The line of a program file at which program `index` grows past `max` instructions. Its lines are
// read one at a time as the program parser reads them: a file with PROGRAM BEGIN blocks holds one
// program a block, any other file is one program; `#` starts a comment.
int LineBeyond(const std::string& file, int index, std::size_t max, const vm::ControllerDef& def) {
  const std::string text = ReadTextFile(file, "program");
  std::vector<std::string> lines;
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string line = text.substr(begin, end - begin);
    lines.push_back(line.substr(0, line.find('#')));
    begin = end + 1;
  }
  const bool blocks = std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return Upper(l).find("PROGRAM BEGIN") != std::string::npos;
  });
  int block = -1;
  bool inside = !blocks;
  std::size_t count = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (blocks && Upper(lines[i]).find("PROGRAM BEGIN") != std::string::npos) {
      inside = ++block == index;
      continue;
    }
    if (blocks && Upper(lines[i]).find("PROGRAM END") != std::string::npos) inside = false;
    if (!inside || lines[i].find_first_not_of(" \t\r\v\f") == std::string::npos) continue;
    try {
      count += vm::ParsePrograms(lines[i], file, def).size();
    } catch (const vm::EmptyProgramError&) {
      // a line that holds no instruction (a SIGEL 1.3 line without a mnemonic)
    }
    if (count > max) return static_cast<int>(i) + 1;
  }
  return 1;
}

// an imported program longer than the experiment allows, named by its file and line
InputError TooLong(const Imported& x, const config::Experiment& e) {
  const auto max = static_cast<std::size_t>(e.evolution.max_length);
  const std::string where =
      x.file.empty() ? x.where
                     : fmt::format("{}:{}: program {} of the file", x.file,
                                   LineBeyond(x.file, x.index, max, e.controller), x.index + 1);
  return InputError(fmt::format("init.import: {} has {} instructions, more than evolution.max_length = {}", where,
                                x.program.size(), max));
}

// every program of the path, counting their lines against kMaxImportedLines as they come
class ImportLoader {
 public:
  ImportLoader(const std::string& path, const vm::ControllerDef& controller) : path_(path), controller_(controller) {}

  std::vector<Imported> Load() {
    if (!fs::exists(path_)) throw InputError(fmt::format("init.import: {}: no such file or folder", path_));
    if (!fs::is_directory(path_)) {
      AddFile(path_);
    } else if (fs::exists(fs::path(path_) / "sigel.db")) {
      AddStore();
      if (out_.empty()) throw InputError(fmt::format("init.import: {}: holds no stored population yet", path_));
    } else {
      std::vector<std::string> files;
      for (const auto& entry : fs::directory_iterator(path_)) {
        if (entry.is_regular_file()) files.push_back(entry.path().string());
      }
      std::sort(files.begin(), files.end());
      for (const std::string& f : files) AddFile(f);
      if (out_.empty()) throw InputError(fmt::format("init.import: {}: the folder holds no program files", path_));
    }
    return std::move(out_);
  }

 private:
  void Add(Imported x) {
    lines_ += static_cast<std::int64_t>(x.program.size());
    if (lines_ > kMaxImportedLines) {
      throw InputError(fmt::format(
          "init.import: {}: the imported programs hold more than {} lines, the most a population may hold "
          "(evolution.population x evolution.max_length)",
          path_, kMaxImportedLines));
    }
    out_.push_back(std::move(x));
  }
  void AddFile(const std::string& file) {
    std::vector<vm::Program> programs = vm::LoadProgramsFile(file, controller_);
    for (std::size_t i = 0; i < programs.size(); ++i) Add({std::move(programs[i]), file, static_cast<int>(i), ""});
  }
  // every run's latest population, best first
  void AddStore() {
    const store::Store source = store::Store::Open(path_, false);
    std::vector<Found> all;
    for (const store::RunRecord& run : source.Runs()) {
      if (run.generation < 0) continue;
      for (evo::Individual& ind : source.PopulationAt(run.run, -1)) all.push_back({run.run, run.generation, ind});
    }
    std::stable_sort(all.begin(), all.end(),
                     [](const Found& a, const Found& b) { return a.individual.fitness > b.individual.fitness; });
    for (Found& f : all) {
      Add({std::move(f.individual.program), "", 0,
           fmt::format("{}: run {}, generation {}, individual {}", source.path(), f.run, f.generation,
                       f.individual.id)});
    }
  }

  const std::string& path_;
  const vm::ControllerDef& controller_;
  std::vector<Imported> out_;
  std::int64_t lines_ = 0;
};

}  // namespace

std::vector<vm::Program> CheckedImports(const config::Experiment& e) {
  if (e.init.import_fraction <= 0.0) return {};
  std::vector<Imported> imported = ImportLoader(e.init.import, e.controller).Load();
  std::vector<vm::Program> programs;
  for (std::size_t i = 0; i < imported.size(); ++i) {
    try {
      vm::Decode(imported[i].program, e.controller);
    } catch (const InputError& error) {
      throw InputError(fmt::format("init.import: {}: program {}: {}", e.init.import, i + 1, error.what()));
    }
    // the population's bounds hold for imports too: no program longer than evolution.max_length
    if (imported[i].program.size() > static_cast<std::size_t>(e.evolution.max_length)) throw TooLong(imported[i], e);
    programs.push_back(std::move(imported[i].program));
  }
  return programs;
}

std::vector<vm::Program> ImportPrograms(const std::string& path, const vm::ControllerDef& controller) {
  std::vector<vm::Program> programs;
  for (Imported& x : ImportLoader(path, controller).Load()) programs.push_back(std::move(x.program));
  return programs;
}

}  // namespace sigel::experiment
