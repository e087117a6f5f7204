// The experiment engine as a library: observers see every step in order, a stop token stops at a
// generation boundary with everything stored, a stopped experiment resumes to the digests of an
// uninterrupted one, and the queries find the best individual.
#include "sigel/experiment/output_folder.h"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/eval/serial_evaluator.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/robot.h"

namespace sigel::experiment {
namespace {

namespace fs = std::filesystem;

constexpr const char* kExperiment = R"(
name = "engine"
seed = 3
runs = 2
[robot]
model = "hopper"
[simulation]
duration = 0.2
[evolution]
population = 8
generations = 4
min_length = 5
max_length = 30
)";

// writes down every call, and can ask to stop after a given generation of a given run
class Recorder final : public Observer {
 public:
  void ExperimentStarted(const ExperimentStart& s) override {
    events.push_back("start " + s.name + " " + std::to_string(s.remaining_generations));
  }
  void RunStarted(int run, int from) override {
    events.push_back("run " + std::to_string(run) + " from " + std::to_string(from));
  }
  void EvaluationDone(int /*run*/, std::uint64_t /*id*/, const sim::EpisodeResult& /*r*/) override { ++evaluations; }
  void GenerationDone(int run, const evo::GenerationStats& s) override {
    events.push_back("gen " + std::to_string(run) + "." + std::to_string(s.generation));
    generation_evaluations += s.evaluations;
    if (run == stop_run && s.generation == stop_generation) stop.RequestStop();
  }
  void RunFinished(const store::RunRecord& r) override { events.push_back("finished " + std::to_string(r.run)); }
  void ExperimentFinished(const ExperimentSummary& s) override { events.push_back(s.stopped ? "stopped" : "done"); }

  std::vector<std::string> events;
  std::int64_t evaluations = 0;
  std::int64_t generation_evaluations = 0;
  int stop_run = -1;
  int stop_generation = -1;
  StopSource stop;
};

class OutputFolderTest : public ::testing::Test {
 protected:
  OutputFolderTest() : dir_(fs::temp_directory_path() / ("sigel_engine_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    source_ = (dir_ / "engine.toml").string();
    std::ofstream(source_) << kExperiment;
  }
  ~OutputFolderTest() override { fs::remove_all(dir_); }

  OutputFolder Create(const std::string& name) {
    return OutputFolder::Create((dir_ / name).string(), config::LoadExperiment(source_), source_, false);
  }
  static std::vector<std::string> Digests(const OutputFolder& folder) {
    std::vector<std::string> out;
    for (const store::RunRecord& r : folder.Runs()) out.push_back(r.digest);
    return out;
  }

  fs::path dir_;
  std::string source_;
};

TEST_F(OutputFolderTest, ObserversSeeEveryStepInOrder) {
  // one after another: the whole sequence is fixed
  OutputFolder sequential = Create("seq");
  Recorder one;
  RunLocally(sequential, 2, one, {}, {.side_by_side = false});
  const std::vector<std::string> expected = {
      "start engine 10", "run 0 from -1", "gen 0.0", "gen 0.1", "gen 0.2", "gen 0.3", "gen 0.4",    "finished 0",
      "run 1 from -1",   "gen 1.0",       "gen 1.1", "gen 1.2", "gen 1.3", "gen 1.4", "finished 1", "done"};
  EXPECT_EQ(one.events, expected);
  // side by side: each run's calls in its own order, between the experiment's start and end
  OutputFolder folder = Create("a");
  Recorder recorder;
  const ExperimentSummary summary = RunLocally(folder, 2, recorder);
  EXPECT_EQ(recorder.events.front(), "start engine 10");
  EXPECT_EQ(recorder.events.back(), "done");
  for (const char run : {'0', '1'}) {
    std::vector<std::string> mine;
    for (const std::string& event : recorder.events) {
      if (event.find(std::string(" ") + run) != std::string::npos && event.rfind("start", 0) != 0)
        mine.push_back(event);
    }
    const std::string r(1, run);
    const std::vector<std::string> want = {"run " + r + " from -1", "gen " + r + ".0", "gen " + r + ".1",
                                           "gen " + r + ".2",       "gen " + r + ".3", "gen " + r + ".4",
                                           "finished " + r};
    EXPECT_EQ(mine, want);
  }
  EXPECT_EQ(Digests(folder), Digests(sequential));
  EXPECT_FALSE(summary.stopped);
  EXPECT_EQ(recorder.evaluations, recorder.generation_evaluations);
  EXPECT_EQ(summary.evaluations, recorder.evaluations);
  EXPECT_GE(summary.evaluations, 16);
  ASSERT_EQ(summary.runs.size(), 2u);
  EXPECT_TRUE(summary.runs[0].finished && summary.runs[1].finished);
  EXPECT_TRUE(folder.finished());
  EXPECT_TRUE(fs::exists(dir_ / "a" / "experiment.toml"));
}

TEST_F(OutputFolderTest, StopsAtAGenerationBoundaryAndResumesToTheSameDigests) {
  std::vector<std::string> reference;
  {
    OutputFolder folder = Create("ref");
    Recorder recorder;
    RunLocally(folder, 1, recorder);
    reference = Digests(folder);
  }
  {
    OutputFolder folder = Create("stopped");
    Recorder recorder;
    recorder.stop_run = 1;
    recorder.stop_generation = 2;
    const ExperimentSummary summary = RunLocally(folder, 2, recorder, recorder.stop.token());
    EXPECT_TRUE(summary.stopped);
    EXPECT_EQ(recorder.events.back(), "stopped");
    EXPECT_FALSE(folder.finished());
    // every run stopped at its next generation boundary, stored up to it
    const std::vector<store::RunRecord> runs = folder.Runs();
    EXPECT_EQ(runs[1].generation, 2);
    EXPECT_FALSE(runs[1].finished);
    EXPECT_GE(runs[0].generation, 0);  // where it was when asked to stop
    const int first = runs[0].finished ? 1 : 0;
    EXPECT_EQ(summary.stopped_run, first);
    EXPECT_EQ(summary.stopped_generation, runs[static_cast<std::size_t>(first)].generation);
  }
  OutputFolder folder = OutputFolder::Open((dir_ / "stopped").string(), true);
  Recorder recorder;
  RunLocally(folder, 2, recorder);
  EXPECT_NE(std::find(recorder.events.begin(), recorder.events.end(), "run 1 from 2"), recorder.events.end());
  EXPECT_EQ(Digests(folder), reference);
}

// counts what the engine submits to the evaluator its caller built
class CountingEvaluator final : public eval::Evaluator {
 public:
  explicit CountingEvaluator(eval::Evaluator& inner) : inner_(inner) {}
  void Submit(std::uint64_t id, const vm::Program& program) override {
    ++submitted;
    inner_.Submit(id, program);
  }
  eval::EvalOutcome Receive() override { return inner_.Receive(); }
  int workers() const override { return inner_.workers(); }
  int submitted = 0;

 private:
  eval::Evaluator& inner_;
};

// the engine runs on whatever evaluator it is given (here a serial one, as an MPI rank 0 passes
// its MpiEvaluator) and ends where the local threads backend ends
TEST_F(OutputFolderTest, RunsOnTheEvaluatorItsCallerBuilt) {
  OutputFolder local = Create("local");
  Recorder quiet;
  RunLocally(local, 2, quiet);
  OutputFolder given = Create("given");
  const config::Experiment& e = given.experiment();
  const sim::Robot robot = sim::Robot::Load(e.robot);
  eval::SerialEvaluator serial({&robot, e.controller, e.simulation, e.fitness});
  CountingEvaluator counting(serial);
  Recorder recorder;
  const ExperimentSummary summary = given.Run(counting, recorder);
  EXPECT_EQ(Digests(given), Digests(local));
  EXPECT_GT(counting.submitted, 0);
  EXPECT_EQ(counting.submitted, summary.evaluations - summary.cache_hits);
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string RunError(OutputFolder& folder, const RunOptions& options) {
  Recorder recorder;
  try {
    RunLocally(folder, 1, recorder, {}, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// resume goes on with the model and the imports the runs started with, or says what changed
TEST_F(OutputFolderTest, ResumeRefusesAChangedModelOrImportUnlessAccepted) {
  const fs::path model = dir_ / "myrobot.xml";
  const fs::path seed = dir_ / "seed.txt";
  std::ofstream(model) << ReadAll(fs::path(SIGEL_SOURCE_DIR) / "robots" / "hopper.xml");
  std::ofstream(seed) << "LOAD 0,90\nMOVE 1\nDELAY 2\n";
  std::ofstream(source_) << kExperiment << "[init]\nimport = \"" << seed.string() << "\"\nimport_fraction = 0.5\n";
  std::string text = ReadAll(source_);
  text.replace(text.find("\"hopper\""), 8, "\"" + model.string() + "\"");
  std::ofstream(source_) << text;
  const std::string dir = (dir_ / "changing").string();
  {
    OutputFolder folder = Create("changing");
    Recorder recorder;
    recorder.stop_run = 0;
    recorder.stop_generation = 1;
    // one run after the other: run 1 not started
    RunLocally(folder, 1, recorder, recorder.stop.token(), {.side_by_side = false});
    ASSERT_EQ(folder.Runs()[1].generation, -1);
  }
  // a comment changes nothing that is simulated
  std::ofstream(model, std::ios::app) << "<!-- edited -->\n";
  {
    OutputFolder folder = OutputFolder::Open(dir, true);
    Recorder recorder;
    recorder.stop_run = 0;
    recorder.stop_generation = 2;
    RunLocally(folder, 1, recorder, recorder.stop.token(), {.side_by_side = false});
    ASSERT_EQ(folder.Runs()[0].generation, 2);
  }
  std::string changed = ReadAll(model);
  changed.replace(changed.find("mass=\"0.8\""), 11, "mass=\"0.9\"");
  std::ofstream(model) << changed;
  {
    OutputFolder folder = OutputFolder::Open(dir, true);
    const std::string error = RunError(folder, {.side_by_side = false});
    EXPECT_NE(error.find(model.string() + ": the robot model differs from the one " + dir +
                         " started with: the file itself changed"),
              std::string::npos)
        << error;
    EXPECT_NE(error.find("sigel resume " + dir + " --accept-changed-model"), std::string::npos) << error;
    EXPECT_EQ(folder.Runs()[0].generation, 2);  // nothing ran
  }
  // accepted once, the folder goes on with the new model, and the next resume does not ask again
  {
    OutputFolder folder = OutputFolder::Open(dir, true);
    Recorder recorder;
    recorder.stop_run = 0;
    recorder.stop_generation = 3;
    RunLocally(folder, 1, recorder, recorder.stop.token(), {.side_by_side = false, .accept_changed_model = true});
    ASSERT_EQ(folder.Runs()[0].generation, 3);
  }
  // run 1 starts now: its imports must be those run 0 started with
  std::ofstream(seed) << "LOAD 0,-90\nMOVE 1\n";
  {
    OutputFolder folder = OutputFolder::Open(dir, true);
    const std::string error = RunError(folder, {.side_by_side = false});
    EXPECT_NE(error.find("init.import = \"" + seed.string() +
                         "\": the imported programs differ from those the first runs of " + dir + " started with"),
              std::string::npos)
        << error;
  }
}

TEST_F(OutputFolderTest, TheCacheCountsItsHitsAndChangesNoDigest) {
  config::Experiment off = config::LoadExperiment(source_);
  off.cache_entries = 0;
  OutputFolder without = OutputFolder::Create((dir_ / "off").string(), off, source_, false);
  Recorder quiet;
  RunLocally(without, 2, quiet);
  OutputFolder with = Create("on");
  Recorder recorder;
  const ExperimentSummary summary = RunLocally(with, 2, recorder);
  EXPECT_EQ(Digests(with), Digests(without));
  std::int64_t hits = 0;
  std::int64_t evaluations = 0;
  for (const store::RunRecord& r : with.Runs()) {
    hits += r.cache_hits;
    evaluations += r.evaluations;
  }
  EXPECT_GT(hits, 0);
  EXPECT_EQ(hits, summary.cache_hits);
  EXPECT_EQ(evaluations, summary.evaluations);
  std::int64_t per_generation = 0;
  for (const evo::GenerationStats& g : with.Stats(0)) per_generation += g.cache_hits;
  EXPECT_EQ(per_generation, with.Runs()[0].cache_hits);
  for (const store::RunRecord& r : without.Runs()) {
    EXPECT_EQ(r.cache_hits, 0);
    EXPECT_GT(r.evaluations, 0);
  }
}

TEST_F(OutputFolderTest, BestIsTheFittestOfTheAskedPopulations) {
  OutputFolder folder = Create("q");
  Recorder recorder;
  RunLocally(folder, 2, recorder);
  const std::optional<Found> best = folder.Best();
  ASSERT_TRUE(best.has_value());
  double top = -1.0;
  for (int run = 0; run < 2; ++run) {
    for (const evo::Individual& ind : folder.Population(run)) top = std::max(top, ind.fitness);
  }
  EXPECT_EQ(best->individual.fitness, top);
  EXPECT_EQ(best->generation, 4);
  for (int run = 0; run < 2; ++run) {
    const std::optional<Found> in_run = folder.Best(run, 0);
    ASSERT_TRUE(in_run.has_value());
    EXPECT_EQ(in_run->run, run);
    EXPECT_EQ(in_run->generation, 0);
    for (const evo::Individual& ind : folder.Population(run, 0)) EXPECT_LE(ind.fitness, in_run->individual.fitness);
  }
  EXPECT_THROW(folder.Best(2), InputError);
}

// --- a real store damaged byte by byte --------------------------------------------

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// the offset of the one place `pattern` is in `bytes` (npos, failing, where it is not exactly one)
std::size_t FindOnce(const std::string& bytes, const std::string& pattern) {
  const std::size_t at = bytes.find(pattern);
  EXPECT_NE(at, std::string::npos) << "pattern not found";
  EXPECT_EQ(bytes.find(pattern, at + 1), std::string::npos) << "pattern found twice";
  return at;
}

// a double as SQLite stores it in a record: 8 bytes, big-endian
std::string BigEndian(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  std::string out(8, '\0');
  for (int k = 0; k < 8; ++k) out[static_cast<std::size_t>(k)] = static_cast<char>(bits >> (8 * (7 - k)));
  return out;
}

std::string QueryText(const fs::path& db, const char* sql) {
  sqlite3* h = nullptr;
  sqlite3_stmt* q = nullptr;
  std::string out;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK &&
      sqlite3_prepare_v2(h, sql, -1, &q, nullptr) == SQLITE_OK && sqlite3_step(q) == SQLITE_ROW) {
    out = reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
  }
  sqlite3_finalize(q);
  sqlite3_close(h);
  return out;
}

std::string Error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// One flipped byte in a runs, generations or meta row of a real store: status and resume both
// give the error naming the store, the table and the row, and nothing is written. Unchecked, the
// first would mark the stopped run finished (resume: "nothing to resume").
TEST_F(OutputFolderTest, AFlippedByteInARunGenerationOrMetaRowIsAnErrorAndNothingIsWritten) {
  std::string one = kExperiment;
  one.replace(one.find("runs = 2"), 8, "runs = 1");
  std::ofstream(source_) << one;
  const std::string dir = (dir_ / "flipped").string();
  std::string digest;
  std::string model_hash;
  double wall = 0.0;
  {
    OutputFolder folder = Create("flipped");
    Recorder recorder;
    recorder.stop_run = 0;
    recorder.stop_generation = 2;
    RunLocally(folder, 1, recorder, recorder.stop.token());
    ASSERT_FALSE(folder.finished());
    digest = folder.Runs()[0].digest;
    wall = folder.Stats(0)[1].wall_seconds;
    model_hash = folder.store().Meta("model_hash").value_or("");
  }
  const fs::path db = fs::path(dir) / "sigel.db";
  ASSERT_FALSE(fs::exists(db.string() + "-wal"));  // closed: everything is in the file itself
  const std::string intact = Bytes(db);
  struct Damage {
    std::string what;
    std::size_t at;
    std::string row;
  };
  // the runs row's header: finished 0 (serial type 8), best_fitness a double (7), the digest 16
  // characters of text (45), the checksum 8 bytes (6); type 8 -> 9 reads finished = 1
  const std::vector<Damage> damages = {
      {"the run's finished flag", FindOnce(intact, std::string("\x08\x07\x2d\x06", 4)), "runs row 0"},
      {"a character of the run's digest", FindOnce(intact, digest) + 5, "runs row 0"},
      {"a bit of generation 1's wall time", FindOnce(intact, BigEndian(wall)) + 7,
       "generations row of run 0, generation 1"},
      {"a character of the model's hash", FindOnce(intact, model_hash) + 3, "meta row model_hash"},
  };
  for (const Damage& d : damages) {
    ASSERT_NE(d.at, std::string::npos) << d.what;
    std::string flipped = intact;
    flipped[d.at] = static_cast<char>(flipped[d.at] ^ 1);
    std::ofstream(db, std::ios::binary | std::ios::trunc) << flipped;
    if (&d == &damages.front()) {
      EXPECT_EQ(QueryText(db, "SELECT finished FROM runs"), "1");
    }
    const std::string expected = db.string() + ": " + d.row + " is damaged (checksum mismatch)";
    const std::string status = Error([&] { store::Store::Open(dir, false).Runs(); });
    EXPECT_NE(status.find(expected), std::string::npos) << d.what << ": " << status;
    const std::string resume = Error([&] {
      OutputFolder folder = OutputFolder::Open(dir, true);
      if (folder.finished()) return;
      Recorder recorder;
      RunLocally(folder, 1, recorder);
    });
    EXPECT_NE(resume.find(expected), std::string::npos) << d.what << ": " << resume;
    EXPECT_EQ(Bytes(db), flipped) << d.what << ": the database was written";
  }
  // the intact store resumes
  std::ofstream(db, std::ios::binary | std::ios::trunc) << intact;
  OutputFolder folder = OutputFolder::Open(dir, true);
  Recorder recorder;
  RunLocally(folder, 1, recorder);
  EXPECT_TRUE(folder.finished());
}

// DIR/experiment.toml is a copy: resume goes on with the stored experiment, so an edit is refused,
// naming the file and what changed, instead of being ignored; a comment, or no copy, is fine
TEST_F(OutputFolderTest, ResumeRefusesAnEditedExperimentCopy) {
  const std::string dir = (dir_ / "edited").string();
  {
    OutputFolder folder = Create("edited");
    Recorder recorder;
    recorder.stop_run = 0;
    recorder.stop_generation = 1;
    RunLocally(folder, 1, recorder, recorder.stop.token(), {.side_by_side = false});
  }
  const fs::path copy = fs::path(dir) / "experiment.toml";
  const std::string text = ReadAll(copy);
  std::ofstream(copy, std::ios::app) << "# a note of mine\n";
  EXPECT_EQ(Error([&] { OutputFolder::Open(dir, true); }), "");
  std::string edited = text;
  edited.replace(edited.find("generations = 4"), 15, "generations = 9");
  std::ofstream(copy) << edited;
  const std::string error = Error([&] { OutputFolder::Open(dir, true); });
  EXPECT_NE(error.find(copy.string() + ": was edited since the runs started (evolution.generations = 9 there, 4 "
                                       "stored); a resume goes on with the experiment stored in " +
                       dir + "/sigel.db only: undo the edit, or delete the file (resume writes it again)"),
            std::string::npos)
      << error;
  EXPECT_EQ(Error([&] { OutputFolder::Open(dir, false); }), "");  // readers do not care
  std::ofstream(copy) << "runs = [";
  EXPECT_NE(Error([&] { OutputFolder::Open(dir, true); }).find("was edited since the runs started (it no longer reads"),
            std::string::npos);
  fs::remove(copy);
  {
    OutputFolder folder = OutputFolder::Open(dir, true);
    Recorder recorder;
    RunLocally(folder, 1, recorder);
    EXPECT_TRUE(folder.finished());
  }
  EXPECT_EQ(ReadAll(copy), text);
}

// imports obey the population's bounds: a program longer than evolution.max_length is refused,
// named by its file and the line where it grows past it, or by the store's individual
TEST_F(OutputFolderTest, AnImportLongerThanMaxLengthIsRefusedNamingFileAndLine) {
  const fs::path plain = dir_ / "long.txt";
  {
    std::ofstream out(plain);
    out << "# a comment, then 31 instructions and a blank line\n";
    for (int i = 0; i < 31; ++i) out << (i == 10 ? "\n" : "") << "LOAD 0," << i << "\n";
  }
  const fs::path blocks = dir_ / "blocks.txt";
  {
    std::ofstream out(blocks);
    out << "name: first\nPROGRAM BEGIN{\nMOVE 1\n}PROGRAM END;\nPROGRAM BEGIN{\n";
    for (int i = 0; i < 32; ++i) out << "ADD 1," << i << "\n";
    out << "}PROGRAM END;\n";
  }
  const auto imports = [&](const fs::path& from, int max_length) {
    config::Experiment e = config::LoadExperiment(source_);
    e.evolution.min_length = 2;
    e.evolution.max_length = max_length;
    e.init.import = from.string();
    e.init.import_fraction = 0.5;
    return Error([&] { CheckedImports(e); });
  };
  EXPECT_EQ(imports(plain, 31), "");
  // line 1 a comment, 2..11 instructions 1..10, 12 blank, 13 on instruction 11 on: the 31st on 33
  EXPECT_EQ(imports(plain, 30), "init.import: " + plain.string() +
                                    ":33: program 1 of the file has 31 instructions, more than evolution.max_length = 30");
  EXPECT_EQ(imports(blocks, 30), "init.import: " + blocks.string() +
                                     ":36: program 2 of the file has 32 instructions, more than evolution.max_length = 30");
  // a folder of program files: the same, per file
  fs::create_directories(dir_ / "programs");
  std::ofstream(dir_ / "programs" / "a.txt") << "MOVE 1\n";
  fs::copy_file(blocks, dir_ / "programs" / "b.txt");
  EXPECT_EQ(imports(dir_ / "programs", 30), "init.import: " + (dir_ / "programs" / "b.txt").string() +
                                                 ":36: program 2 of the file has 32 instructions, more than "
                                                 "evolution.max_length = 30");
  // an output folder's populations
  {
    OutputFolder folder = Create("source");
    Recorder recorder;
    RunLocally(folder, 1, recorder);
  }
  const std::string error = imports(dir_ / "source", 2);
  EXPECT_NE(error.find("init.import: " + (dir_ / "source" / "sigel.db").string() + ": run "), std::string::npos)
      << error;
  EXPECT_NE(error.find(" instructions, more than evolution.max_length = 2"), std::string::npos) << error;
}

}  // namespace
}  // namespace sigel::experiment
