#include "sigel/store/store.h"

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/common/rng.h"
#include "sigel/vm/program_generator.h"

namespace sigel::store {
namespace {

namespace fs = std::filesystem;

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("sigel-store-test-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static ExperimentRecord Experiment() {
    return {"exp", "/x/exp.toml", "name = \"exp\"\n", "name = \"exp\"\nruns = 2\n"};
  }
  static std::vector<RunRecord> Runs() {
    std::vector<RunRecord> runs(2);
    runs[0].run = 0;
    runs[0].seed = 0xfedcba9876543210ULL;  // above INT64_MAX: stored as its bits
    runs[0].generations = 5;
    runs[1].run = 1;
    runs[1].seed = 7;
    runs[1].generations = 5;
    return runs;
  }
  static evo::EvolutionState State(int generation, std::uint64_t seed) {
    evo::EvolutionState s;
    s.generation = generation;
    Rng rng(seed);
    s.master = rng.state();
    s.next_id = 100 + static_cast<std::uint64_t>(generation);
    for (int i = 0; i < 6; ++i) {
      evo::Individual ind;
      ind.id = static_cast<std::uint64_t>(generation * 10 + i + 1);
      ind.program = vm::RandomProgram(vm::Language::AllInstructions(), 0, 30, rng);
      ind.fitness = rng.Unit();
      ind.evaluated = i != 3;
      ind.origin = static_cast<evo::Origin>(i % 5);
      ind.parent1 = 3;
      ind.parent2 = static_cast<std::uint64_t>(i);
      ind.generation = generation;
      s.population.push_back(ind);
    }
    return s;
  }
  void Save(Store& store, int run, const evo::EvolutionState& s) {
    evo::GenerationStats stats;
    stats.generation = s.generation;
    stats.best = 1.5;
    stats.evaluations = 6;
    stats.cache_hits = 2;
    store.SaveGeneration(run, stats, s.population, s, s.population[0], "digest", s.generation == 5);
  }

  std::string dir_;
};

void ExpectSame(const evo::Population& a, const evo::Population& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].program, b[i].program);
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].fitness, b[i].fitness);
    EXPECT_EQ(a[i].evaluated, b[i].evaluated);
    EXPECT_EQ(a[i].origin, b[i].origin);
    EXPECT_EQ(a[i].parent2, b[i].parent2);
    EXPECT_EQ(a[i].generation, b[i].generation);
  }
}

TEST_F(StoreTest, CheckpointsGiveBackTheExactState) {
  {
    Store store = Store::Create(dir_, Experiment(), Runs(), false);
    EXPECT_FALSE(store.LatestCheckpoint(0));
    Save(store, 0, State(0, 1));
    Save(store, 0, State(1, 2));
    Save(store, 1, State(0, 3));
  }
  const Store store = Store::Open(dir_, false);
  EXPECT_EQ(store.Experiment().resolved, Experiment().resolved);
  const std::vector<RunRecord> runs = store.Runs();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].seed, 0xfedcba9876543210ULL);
  EXPECT_EQ(runs[0].generation, 1);
  EXPECT_FALSE(runs[0].finished);
  const evo::EvolutionState expected = State(1, 2);
  const auto state = store.LatestCheckpoint(0);
  ASSERT_TRUE(state);
  EXPECT_EQ(state->generation, 1);
  EXPECT_EQ(state->master, expected.master);
  EXPECT_EQ(state->next_id, expected.next_id);
  ExpectSame(state->population, expected.population);
  ExpectSame(store.PopulationAt(0, 0), State(0, 1).population);
  EXPECT_EQ(store.Stats(0).size(), 2u);
  EXPECT_THROW(store.PopulationAt(0, 7), InputError);
}

TEST_F(StoreTest, AFolderWithResultsIsRefusedUnlessReplaced) {
  { Store::Create(dir_, Experiment(), Runs(), false); }
  EXPECT_THROW(Store::Create(dir_, Experiment(), Runs(), false), InputError);
  Store replaced = Store::Create(dir_, Experiment(), Runs(), true);
  EXPECT_EQ(replaced.Runs().size(), 2u);
}

TEST_F(StoreTest, TwoWritersNeverShareAFolder) {
  Store first = Store::Create(dir_, Experiment(), Runs(), false);
  try {
    Store::Open(dir_, true);
    FAIL() << "a second writer was let in";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another sigel process"), std::string::npos);
  }
  // readers are welcome
  EXPECT_EQ(Store::Open(dir_, false).Runs().size(), 2u);
}

TEST_F(StoreTest, DeletingTheLockFileDoesNotLetASecondWriterIn) {
  Store first = Store::Create(dir_, Experiment(), Runs(), false);
  fs::remove(dir_ + "/sigel.lock");
  try {
    Store::Open(dir_, true);
    FAIL() << "a second writer was let in after the lock file was deleted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another sigel process (it holds the folder's lock)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Store::Create(dir_, Experiment(), Runs(), true), InputError);
}

void ExecSql(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  sqlite3_close(h);
}

std::string Error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// a row changed behind sigel's back (a flipped bit, a hand edit) no longer matches its checksum
TEST_F(StoreTest, ADamagedProgramOrCheckpointRowIsAnErrorNamingIt) {
  {
    Store store = Store::Create(dir_, Experiment(), Runs(), false);
    for (int g = 0; g < 3; ++g) Save(store, 0, State(g, static_cast<std::uint64_t>(g)));
  }
  const std::string db = dir_ + "/sigel.db";
  // individual 23: generation 2's third; its program's last byte changed
  ExecSql(
      db,
      "UPDATE individuals SET program = substr(program, 1, length(program) - 1) || x'07' WHERE run = 0 AND id = 23");
  {
    const Store s = Store::Open(dir_, false);
    const std::string expected =
        "damaged row: run 0, generation 2, individual 23 does not match its checksum; restore the database from a copy";
    EXPECT_NE(Error([&] { s.PopulationAt(0, 2); }).find(expected), std::string::npos);
    EXPECT_NE(Error([&] { s.LatestCheckpoint(0); }).find(expected), std::string::npos);
    EXPECT_NE(Error([&] { s.Individuals(0); }).find(expected), std::string::npos);
    EXPECT_NE(Error([&] { s.FindIndividual(0, 23); }).find(expected), std::string::npos);
    EXPECT_EQ(Error([&] { s.PopulationAt(0, 1); }), "");  // the other generations are intact
  }
  ExecSql(db, "UPDATE individuals SET fitness = fitness + 1e-9 WHERE run = 0 AND id = 12");
  EXPECT_NE(Error([&] {
              Store::Open(dir_, false).PopulationAt(0, 1);
            }).find("damaged row: run 0, generation 1, individual 12 does not match its checksum"),
            std::string::npos);
  ExecSql(db, "UPDATE checkpoints SET next_id = next_id + 1 WHERE run = 0 AND generation = 0");
  EXPECT_NE(Error([&] {
              Store::Open(dir_, false).PopulationAt(0, 0);
            }).find("damaged row: the checkpoint of run 0, generation 0 does not match its checksum"),
            std::string::npos);
  // rows of a database from before the checksums are read unverified
  ExecSql(db, "UPDATE individuals SET checksum = NULL; UPDATE checkpoints SET checksum = NULL");
  EXPECT_EQ(Error([&] { Store::Open(dir_, false).PopulationAt(0, 0); }), "");
}

// every kCheckpointEvery generations the log is copied into the database file: a lost -wal loses
// only the generations since
TEST_F(StoreTest, TheDatabaseFileAloneHoldsAllButTheLastFewGenerations) {
  const std::string db = dir_ + "/sigel.db";
  const std::string copy = dir_ + "-copy";
  fs::remove_all(copy);
  Store store = Store::Create(dir_, Experiment(), Runs(), false);
  for (int g = 0; g < kCheckpointEvery + 2; ++g) Save(store, 0, State(g, static_cast<std::uint64_t>(g)));
  fs::create_directories(copy);
  fs::copy_file(db, copy + "/sigel.db");  // without its -wal
  {
    const Store alone = Store::Open(copy, false);
    EXPECT_EQ(alone.Stats(0).size(), static_cast<std::size_t>(kCheckpointEvery));
    ASSERT_TRUE(alone.LatestCheckpoint(0).has_value());
    EXPECT_EQ(alone.LatestCheckpoint(0)->generation, kCheckpointEvery - 1);
  }
  fs::remove_all(copy);
}

void SetSchemaVersion(const std::string& db, const std::string& version) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  const std::string sql = "UPDATE meta SET value = '" + version + "' WHERE key = 'schema_version'";
  ASSERT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(h);
}

std::string OpenError(const std::string& dir) {
  try {
    Store::Open(dir, false);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(StoreTest, OtherSchemaVersionsAreRejectedClearly) {
  { Store::Create(dir_, Experiment(), Runs(), false); }
  const std::string db = dir_ + "/sigel.db";
  SetSchemaVersion(db, "2");
  EXPECT_NE(OpenError(dir_).find("schema version 2 is newer than this sigel reads (1)"), std::string::npos);
  SetSchemaVersion(db, "0");
  EXPECT_NE(OpenError(dir_).find("schema version 0 is older than this sigel reads (1)"), std::string::npos);
  SetSchemaVersion(db, "1");
  EXPECT_EQ(OpenError(dir_), "");
}

TEST_F(StoreTest, CountsEvaluationsAndCacheHitsPerRunAndReadsDatabasesFromBeforeTheCache) {
  {
    Store store = Store::Create(dir_, Experiment(), Runs(), false);
    for (int g = 0; g < 3; ++g) Save(store, 0, State(g, static_cast<std::uint64_t>(g)));
    EXPECT_EQ(store.Runs()[0].evaluations, 18);
    EXPECT_EQ(store.Runs()[0].cache_hits, 6);
    EXPECT_EQ(store.Runs()[1].evaluations, 0);
    EXPECT_EQ(store.Stats(0)[2].cache_hits, 2);
    EXPECT_EQ(store.Individuals(0).size(), 18u);
  }
  // a database written before the column existed
  {
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open((dir_ + "/sigel.db").c_str(), &h), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(h, "ALTER TABLE generations DROP COLUMN cache_hits", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(h);
  }
  {
    const Store reader = Store::Open(dir_, false);
    EXPECT_EQ(reader.Runs()[0].evaluations, 18);
    EXPECT_EQ(reader.Runs()[0].cache_hits, 0);
    EXPECT_EQ(reader.Stats(0).size(), 3u);
  }
  // a writer adds it, and later generations count their hits
  Store writer = Store::Open(dir_, true);
  Save(writer, 0, State(3, 3));
  EXPECT_EQ(writer.Runs()[0].cache_hits, 2);
  EXPECT_EQ(writer.Runs()[0].evaluations, 24);
}

TEST_F(StoreTest, CorruptTruncatedOrForeignFilesGiveClearErrors) {
  fs::create_directories(dir_);
  const std::string db = dir_ + "/sigel.db";
  EXPECT_NE(OpenError(dir_).find("no sigel database here"), std::string::npos);
  std::ofstream(db) << "this is not a database, just text that is long enough to look like a header...";
  EXPECT_NE(OpenError(dir_).find("not a readable sigel database"), std::string::npos) << OpenError(dir_);
  fs::remove(db);
  std::ofstream(db).close();  // empty: SQLite sees an empty database without our tables
  EXPECT_NE(OpenError(dir_).find("not a readable sigel database"), std::string::npos) << OpenError(dir_);
  fs::remove(db);
  {
    Store store = Store::Create(dir_, Experiment(), Runs(), false);
    for (int g = 0; g < 5; ++g) Save(store, 0, State(g, static_cast<std::uint64_t>(g)));
  }
  // cut the file in half
  const auto size = fs::file_size(db);
  for (const char* suffix : {"-wal", "-shm"}) fs::remove(db + suffix);
  fs::resize_file(db, size / 2);
  const std::string error = OpenError(dir_);
  EXPECT_NE(error.find(db), std::string::npos) << error;
  // scribble over the middle of an intact copy
  {
    fs::remove_all(dir_);
    Store store = Store::Create(dir_, Experiment(), Runs(), false);
    for (int g = 0; g < 5; ++g) Save(store, 0, State(g, static_cast<std::uint64_t>(g)));
  }
  for (const char* suffix : {"-wal", "-shm"}) fs::remove(db + suffix);
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(db) / 2));
    const std::string junk(3000, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  // the integrity check at opening finds it
  const std::string damaged = OpenError(dir_);
  EXPECT_NE(damaged.find(db), std::string::npos) << damaged;
  EXPECT_NE(damaged.find("damaged"), std::string::npos) << damaged;
}

}  // namespace
}  // namespace sigel::store
