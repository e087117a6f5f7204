// The experiment engine as a library: observers see every step in order, a stop token stops at a
// generation boundary with everything stored, a stopped experiment resumes to the digests of an
// uninterrupted one, and the queries find the best individual.
#include "sigel/experiment/output_folder.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/sim/episode.h"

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
  sequential.Run({2, nullptr, false}, one);
  const std::vector<std::string> expected = {
      "start engine 10", "run 0 from -1", "gen 0.0", "gen 0.1", "gen 0.2", "gen 0.3", "gen 0.4",    "finished 0",
      "run 1 from -1",   "gen 1.0",       "gen 1.1", "gen 1.2", "gen 1.3", "gen 1.4", "finished 1", "done"};
  EXPECT_EQ(one.events, expected);
  // side by side: each run's calls in its own order, between the experiment's start and end
  OutputFolder folder = Create("a");
  Recorder recorder;
  const ExperimentSummary summary = folder.Run({2, nullptr}, recorder);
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
    folder.Run({1, nullptr}, recorder);
    reference = Digests(folder);
  }
  {
    OutputFolder folder = Create("stopped");
    Recorder recorder;
    recorder.stop_run = 1;
    recorder.stop_generation = 2;
    const ExperimentSummary summary = folder.Run({2, nullptr}, recorder, recorder.stop.token());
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
  folder.Run({2, nullptr}, recorder);
  EXPECT_NE(std::find(recorder.events.begin(), recorder.events.end(), "run 1 from 2"), recorder.events.end());
  EXPECT_EQ(Digests(folder), reference);
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string RunError(OutputFolder& folder, const RunOptions& options) {
  Recorder recorder;
  try {
    folder.Run(options, recorder);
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
    folder.Run({1, nullptr, false}, recorder, recorder.stop.token());  // one run after the other: run 1 not started
    ASSERT_EQ(folder.Runs()[1].generation, -1);
  }
  // a comment changes nothing that is simulated
  std::ofstream(model, std::ios::app) << "<!-- edited -->\n";
  {
    OutputFolder folder = OutputFolder::Open(dir, true);
    Recorder recorder;
    recorder.stop_run = 0;
    recorder.stop_generation = 2;
    folder.Run({1, nullptr, false}, recorder, recorder.stop.token());
    ASSERT_EQ(folder.Runs()[0].generation, 2);
  }
  std::string changed = ReadAll(model);
  changed.replace(changed.find("mass=\"0.8\""), 11, "mass=\"0.9\"");
  std::ofstream(model) << changed;
  {
    OutputFolder folder = OutputFolder::Open(dir, true);
    const std::string error = RunError(folder, {1, nullptr, false});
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
    RunOptions accept{1, nullptr, false};
    accept.accept_changed_model = true;
    folder.Run(accept, recorder, recorder.stop.token());
    ASSERT_EQ(folder.Runs()[0].generation, 3);
  }
  // run 1 starts now: its imports must be those run 0 started with
  std::ofstream(seed) << "LOAD 0,-90\nMOVE 1\n";
  {
    OutputFolder folder = OutputFolder::Open(dir, true);
    const std::string error = RunError(folder, {1, nullptr, false});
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
  without.Run({2, nullptr}, quiet);
  OutputFolder with = Create("on");
  Recorder recorder;
  const ExperimentSummary summary = with.Run({2, nullptr}, recorder);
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
  folder.Run({2, nullptr}, recorder);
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

}  // namespace
}  // namespace sigel::experiment
