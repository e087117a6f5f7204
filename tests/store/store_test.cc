#include "sigel/store/store.h"

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/common/hash.h"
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

// a database as a sigel of schema 1 left it: no checksums on the decision rows; `before_row_checksums`:
// none on individuals and checkpoints either, `before_cache`: no cache_hits column
void MakeSchema1(const std::string& db, bool before_row_checksums = false, bool before_cache = false) {
  std::string sql;
  for (const char* table : {"meta", "experiment", "runs", "generations"}) {
    sql += std::string("ALTER TABLE ") + table + " DROP COLUMN checksum; ";
  }
  sql += "UPDATE meta SET value = '1' WHERE key = 'schema_version'; ";
  if (before_row_checksums) sql += "UPDATE individuals SET checksum = NULL; UPDATE checkpoints SET checksum = NULL; ";
  if (before_cache) sql += "ALTER TABLE generations DROP COLUMN cache_hits; ";
  ExecSql(db, sql);
}

// a row's checksum as docs/store.md defines it for the decision tables: FNV-1a 64 over each
// field's SQLite type code (8 bytes, little-endian) and value (integers and doubles as 8 bytes
// little-endian, text as its length in 8 bytes and its bytes)
std::int64_t DocumentedChecksum(const std::vector<std::string>& texts) {
  std::uint64_t h = kFnvOffset;
  const auto word = [&h](std::uint64_t v) {
    std::uint8_t b[8];
    for (int k = 0; k < 8; ++k) b[k] = static_cast<std::uint8_t>(v >> (8 * k));
    h = Fnv1a64(b, h);
  };
  for (const std::string& t : texts) {
    word(SQLITE_TEXT);
    word(t.size());
    h = Fnv1a64(t, h);
  }
  return static_cast<std::int64_t>(h);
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
  // from schema 2 on every row has a checksum: one without is damaged
  ExecSql(db, "UPDATE checkpoints SET checksum = NULL WHERE run = 0 AND generation = 1");
  EXPECT_NE(Error([&] {
              Store::Open(dir_, false).PopulationAt(0, 1);
            }).find("damaged row: the checkpoint of run 0, generation 1 does not match its checksum"),
            std::string::npos);
  ExecSql(db, "UPDATE individuals SET checksum = NULL WHERE run = 0 AND id = 21");
  EXPECT_NE(Error([&] {
              Store::Open(dir_, false).FindIndividual(0, 21);
            }).find("damaged row: run 0, generation 2, individual 21 does not match its checksum"),
            std::string::npos);
  // rows of a database from before the checksums are read unverified
  MakeSchema1(db, true);
  EXPECT_EQ(Error([&] { Store::Open(dir_, false).PopulationAt(0, 0); }), "");
}

// the rows that drive decisions (resume, status, report) carry checksums too: a run marked
// finished, a changed statistic, experiment or note is an error naming the table and the row
TEST_F(StoreTest, ADamagedDecisionRowIsAnErrorNamingTableAndRow) {
  {
    Store store = Store::Create(dir_, Experiment(), Runs(), false);
    for (int g = 0; g < 3; ++g) Save(store, 0, State(g, static_cast<std::uint64_t>(g)));
    store.SetMeta("model_hash", "0123456789abcdef");
  }
  const std::string db = dir_ + "/sigel.db";
  const std::string copy = dir_ + "/intact.db";
  fs::copy_file(db, copy);
  const auto restore = [&] { fs::copy_file(copy, db, fs::copy_options::overwrite_existing); };
  const auto expect = [&](const std::string& sql, const std::function<void()>& read, const std::string& row) {
    restore();
    ExecSql(db, sql);
    const std::string error = Error(read);
    EXPECT_NE(error.find(db + ": " + row + " is damaged (checksum mismatch); restore the database from a copy"),
              std::string::npos)
        << sql << ": " << error;
  };
  const auto runs = [&] { Store::Open(dir_, false).Runs(); };
  expect("UPDATE runs SET finished = 1 WHERE run = 0", runs, "runs row 0");
  expect("UPDATE runs SET digest = 'x' || substr(digest, 2) WHERE run = 0", runs, "runs row 0");
  expect("UPDATE runs SET best_fitness = 2.5 WHERE run = 1", runs, "runs row 1");
  expect("UPDATE generations SET evaluations = 7 WHERE run = 0 AND generation = 1", runs,
         "generations row of run 0, generation 1");
  expect("UPDATE generations SET best = best + 1e-12 WHERE run = 0 AND generation = 2",
         [&] { Store::Open(dir_, false).Stats(0); }, "generations row of run 0, generation 2");
  expect("UPDATE generations SET wall_seconds = NULL WHERE run = 0 AND generation = 0", runs,
         "generations row of run 0, generation 0");
  expect("UPDATE experiment SET resolved = replace(resolved, 'runs = 2', 'runs = 3')",
         [&] { Store::Open(dir_, false).Experiment(); }, "experiment row");
  expect("UPDATE meta SET value = 'fedcba9876543210' WHERE key = 'model_hash'", [&] { Store::Open(dir_, false); },
         "meta row model_hash");
  // a damaged key would only make a lookup miss: every meta row is verified at opening
  expect("UPDATE meta SET key = 'model_hasi' WHERE key = 'model_hash'", [&] { Store::Open(dir_, true); },
         "meta row model_hasi");
  // a writer verifies the run's row before it writes the next generation over it
  restore();
  ExecSql(db, "UPDATE runs SET generation = 7 WHERE run = 0");
  Store writer = Store::Open(dir_, true);
  EXPECT_NE(Error([&] { Save(writer, 0, State(3, 3)); }).find("runs row 0 is damaged"), std::string::npos);
  EXPECT_EQ(writer.Stats(0).size(), 3u);  // the generation was not stored
}

std::int64_t Count(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  sqlite3_stmt* q = nullptr;
  EXPECT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  EXPECT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &q, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  const std::int64_t n = sqlite3_step(q) == SQLITE_ROW ? sqlite3_column_int64(q, 0) : -1;
  sqlite3_finalize(q);
  sqlite3_close(h);
  return n;
}

// a database of schema 1 reads as it is; a writer migrates it at opening, filling every checksum
TEST_F(StoreTest, ASchema1DatabaseIsReadAndAWriterMigratesIt) {
  {
    Store store = Store::Create(dir_, Experiment(), Runs(), false);
    for (int g = 0; g < 3; ++g) Save(store, 0, State(g, static_cast<std::uint64_t>(g)));
  }
  const std::string db = dir_ + "/sigel.db";
  MakeSchema1(db, true);
  {
    const Store reader = Store::Open(dir_, false);
    EXPECT_EQ(reader.Meta("schema_version"), "1");
    EXPECT_EQ(reader.Runs()[0].generation, 2);
    EXPECT_EQ(reader.Runs()[0].evaluations, 18);
    ExpectSame(reader.PopulationAt(0, 1), State(1, 1).population);
  }
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM pragma_table_info('runs') WHERE name = 'checksum'"), 0);
  {
    Store writer = Store::Open(dir_, true);
    EXPECT_EQ(writer.Meta("schema_version"), "2");
    Save(writer, 0, State(3, 3));
  }
  for (const char* table : {"meta", "experiment", "runs", "generations", "individuals", "checkpoints"}) {
    EXPECT_EQ(Count(db, std::string("SELECT COUNT(*) FROM ") + table + " WHERE checksum IS NULL"), 0) << table;
  }
  const Store migrated = Store::Open(dir_, false);
  EXPECT_EQ(migrated.Runs()[0].generation, 3);
  EXPECT_EQ(migrated.Runs()[0].evaluations, 24);
  ExpectSame(migrated.PopulationAt(0, 1), State(1, 1).population);
  ExecSql(db, "UPDATE runs SET finished = 1 WHERE run = 1");
  EXPECT_NE(Error([&] { Store::Open(dir_, false).Runs(); }).find("runs row 1 is damaged"), std::string::npos);
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// SQLite's quick check runs before a writer writes anything: a damaged page changes nothing
TEST_F(StoreTest, AWriterRefusesADamagedDatabaseBeforeWriting) {
  {
    Store store = Store::Create(dir_, Experiment(), Runs(), false);
    for (int g = 0; g < 5; ++g) Save(store, 0, State(g, static_cast<std::uint64_t>(g)));
  }
  const std::string db = dir_ + "/sigel.db";
  MakeSchema1(db);  // a writer would migrate this one at once
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(db) / 2));
    const std::string junk(3000, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const std::string before = Bytes(db);
  const std::string error = Error([&] { Store::Open(dir_, true); });
  EXPECT_NE(error.find(db + ": the database is damaged ("), std::string::npos) << error;
  EXPECT_EQ(Bytes(db), before);
  EXPECT_FALSE(fs::exists(db + "-wal") && fs::file_size(db + "-wal") > 0);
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

// as another sigel would write it: with the row's checksum
void SetSchemaVersion(const std::string& db, const std::string& version) {
  ExecSql(db, "UPDATE meta SET value = '" + version + "', checksum = " +
                  std::to_string(DocumentedChecksum({"schema_version", version})) + " WHERE key = 'schema_version'");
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
  SetSchemaVersion(db, "3");
  EXPECT_NE(OpenError(dir_).find("schema version 3 is newer than this sigel reads (2)"), std::string::npos)
      << OpenError(dir_);
  SetSchemaVersion(db, "0");
  EXPECT_NE(OpenError(dir_).find("schema version 0 is older than this sigel reads (1 to 2)"), std::string::npos)
      << OpenError(dir_);
  // a version changed without its checksum is damage, not another version
  ExecSql(db, "UPDATE meta SET value = '3' WHERE key = 'schema_version'");
  EXPECT_NE(OpenError(dir_).find("sigel.db: meta row schema_version is damaged (checksum mismatch)"),
            std::string::npos)
      << OpenError(dir_);
  SetSchemaVersion(db, "2");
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
  MakeSchema1(dir_ + "/sigel.db", false, true);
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
