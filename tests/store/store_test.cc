#include "sigel/store/store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/common/hash.h"
#include "sigel/common/rng.h"
#include "sigel/vm/program_binary.h"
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

// the lock file counts on its own too (where a file system cannot lock a folder, it is all there
// is): a process holding only DIR/sigel.lock keeps writers out, readers not
TEST_F(StoreTest, HoldingOnlyTheLockFileKeepsASecondWriterOut) {
  { Store::Create(dir_, Experiment(), Runs(), false); }
  const std::string file = dir_ + "/sigel.lock";
  const int held = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  try {
    Store::Open(dir_, true);
    ADD_FAILURE() << "a writer was let in while another held " << file;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another sigel process (it holds " + file + ")"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(Store::Open(dir_, false).Runs().size(), 2u);
  ::close(held);
  EXPECT_NO_THROW(Store::Open(dir_, true));  // released: a writer gets in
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

// --- stores as earlier sigels wrote them -----------------------------------------

// FNV-1a 64 over 8-byte little-endian words and length-prefixed bytes, as docs/store.md defines
// the checksums of individuals and checkpoints
class DocumentedHash {
 public:
  DocumentedHash& Word(std::uint64_t v) {
    std::uint8_t b[8];
    for (int k = 0; k < 8; ++k) b[k] = static_cast<std::uint8_t>(v >> (8 * k));
    h_ = Fnv1a64(b, h_);
    return *this;
  }
  DocumentedHash& Real(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    return Word(bits);
  }
  DocumentedHash& Bytes(std::span<const std::uint8_t> bytes) {
    Word(bytes.size());
    h_ = Fnv1a64(bytes, h_);
    return *this;
  }
  std::int64_t value() const { return static_cast<std::int64_t>(h_); }

 private:
  std::uint64_t h_ = kFnvOffset;
};

// how the store of an earlier sigel looked, each as kSchema read at that commit
enum class Schema1 {
  kFirst,      // a81a57a: no cache_hits, no checksums
  kCacheHits,  // 4efcef0: cache_hits
  // 4efcef0 for generation 0, then continued by 0761f7b (its opening added the columns):
  // checksums on the later individuals and checkpoints
  kRowChecksums,
};

// an earlier sigel's SQL, a statement at a time with bound values
class OldSigel {
 public:
  OldSigel(const std::string& db, Schema1 schema) : schema_(schema) {
    EXPECT_EQ(sqlite3_open(db.c_str(), &db_), SQLITE_OK);
    const char* cache_hits = schema == Schema1::kFirst ? "" : "\n  cache_hits INTEGER NOT NULL DEFAULT 0,";
    Exec("BEGIN");
    Exec(std::string(R"SQL(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE experiment (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  name TEXT NOT NULL, source_path TEXT NOT NULL, given TEXT NOT NULL, resolved TEXT NOT NULL);
CREATE TABLE runs (
  run INTEGER PRIMARY KEY, seed INTEGER NOT NULL, generations INTEGER NOT NULL,
  generation INTEGER NOT NULL DEFAULT -1, finished INTEGER NOT NULL DEFAULT 0,
  best_fitness REAL, digest TEXT);
CREATE TABLE generations (
  run INTEGER NOT NULL, generation INTEGER NOT NULL, best REAL, mean REAL, worst REAL,
  evaluations INTEGER, simulated_steps INTEGER, wall_seconds REAL, busy_seconds REAL,)SQL") +
         cache_hits + R"SQL( PRIMARY KEY (run, generation));
CREATE TABLE individuals (
  run INTEGER NOT NULL, id INTEGER NOT NULL, generation INTEGER NOT NULL, origin TEXT NOT NULL,
  parent1 INTEGER NOT NULL, parent2 INTEGER NOT NULL, fitness REAL NOT NULL, evaluated INTEGER NOT NULL,
  program BLOB NOT NULL, PRIMARY KEY (run, id));
CREATE TABLE checkpoints (
  run INTEGER NOT NULL, generation INTEGER NOT NULL, master BLOB NOT NULL, next_id INTEGER NOT NULL,
  slots BLOB NOT NULL, PRIMARY KEY (run, generation));
)SQL");
    Exec("INSERT INTO meta (key, value) VALUES ('schema_version', '1'), ('written_by', 'sigel 0.1.0')");
    Exec("INSERT INTO experiment (id, name, source_path, given, resolved) VALUES (1, 'old', '/x/old.toml', "
         "'name = \"old\"\n', 'name = \"old\"\nruns = 2\n')");
    Exec("INSERT INTO runs (run, seed, generations) VALUES (0, -81985529216486896, 5), (1, 7, 5)");
    Exec("COMMIT");
    Exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;");
  }
  ~OldSigel() { sqlite3_close(db_); }

  // one generation of run 0 as SaveGeneration wrote it then
  void Save(const evo::EvolutionState& s, const std::string& digest) {
    if (schema_ == Schema1::kRowChecksums && s.generation == 1) {
      Exec("ALTER TABLE individuals ADD COLUMN checksum INTEGER; ALTER TABLE checkpoints ADD COLUMN checksum INTEGER");
    }
    const bool checksums = schema_ == Schema1::kRowChecksums && s.generation >= 1;
    Exec("BEGIN IMMEDIATE");
    Run(schema_ == Schema1::kFirst
            ? "INSERT INTO generations (run, generation, best, mean, worst, evaluations, simulated_steps, "
              "wall_seconds, busy_seconds) VALUES (0, ?1, ?2, 0.5, 0.25, 6, 1200, 0.75, 0.125)"
            : "INSERT INTO generations (run, generation, best, mean, worst, evaluations, simulated_steps, "
              "wall_seconds, busy_seconds, cache_hits) VALUES (0, ?1, ?2, 0.5, 0.25, 6, 1200, 0.75, 0.125, 2)",
        {s.generation}, {1.0 + s.generation});
    for (const evo::Individual& x : s.population) {
      const std::vector<std::uint8_t> program = vm::EncodeProgram(x.program);
      const std::string origin(evo::OriginName(x.origin));
      sqlite3_stmt* q = Prepare(
          checksums ? "INSERT INTO individuals (run, id, generation, origin, parent1, parent2, fitness, evaluated, "
                      "program, checksum) VALUES (0, ?, ?, ?, ?, ?, ?, ?, ?, ?)"
                    : "INSERT INTO individuals (run, id, generation, origin, parent1, parent2, fitness, evaluated, "
                      "program) VALUES (0, ?, ?, ?, ?, ?, ?, ?, ?)");
      sqlite3_bind_int64(q, 1, static_cast<std::int64_t>(x.id));
      sqlite3_bind_int64(q, 2, x.generation);
      sqlite3_bind_text(q, 3, origin.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_int64(q, 4, static_cast<std::int64_t>(x.parent1));
      sqlite3_bind_int64(q, 5, static_cast<std::int64_t>(x.parent2));
      sqlite3_bind_double(q, 6, x.fitness);
      sqlite3_bind_int64(q, 7, x.evaluated ? 1 : 0);
      sqlite3_bind_blob(q, 8, program.data(), static_cast<int>(program.size()), SQLITE_TRANSIENT);
      if (checksums) {
        const auto* o = reinterpret_cast<const std::uint8_t*>(origin.data());
        sqlite3_bind_int64(q, 9,
                           DocumentedHash()
                               .Word(0)  // the run
                               .Word(x.id)
                               .Word(static_cast<std::uint64_t>(x.generation))
                               .Bytes({o, origin.size()})
                               .Word(x.parent1)
                               .Word(x.parent2)
                               .Real(x.fitness)
                               .Word(x.evaluated ? 1ULL : 0ULL)
                               .Bytes(program)
                               .value());
      }
      Step(q);
    }
    std::vector<std::uint8_t> master(32), slots;
    std::memcpy(master.data(), s.master.data(), master.size());
    for (const evo::Individual& x : s.population) {
      for (int k = 0; k < 8; ++k) slots.push_back(static_cast<std::uint8_t>(x.id >> (8 * k)));
    }
    sqlite3_stmt* c = Prepare(checksums ? "INSERT INTO checkpoints (run, generation, master, next_id, slots, checksum) "
                                          "VALUES (0, ?, ?, ?, ?, ?)"
                                        : "INSERT INTO checkpoints (run, generation, master, next_id, slots) VALUES "
                                          "(0, ?, ?, ?, ?)");
    sqlite3_bind_int64(c, 1, s.generation);
    sqlite3_bind_blob(c, 2, master.data(), 32, SQLITE_TRANSIENT);
    sqlite3_bind_int64(c, 3, static_cast<std::int64_t>(s.next_id));
    sqlite3_bind_blob(c, 4, slots.data(), static_cast<int>(slots.size()), SQLITE_TRANSIENT);
    if (checksums) {
      sqlite3_bind_int64(c, 5,
                         DocumentedHash()
                             .Word(0)  // the run
                             .Word(static_cast<std::uint64_t>(s.generation))
                             .Bytes(master)
                             .Word(s.next_id)
                             .Bytes(slots)
                             .value());
    }
    Step(c);
    Run("UPDATE runs SET generation = ?1, finished = 0, best_fitness = ?2, digest = ?3 WHERE run = 0", {s.generation},
        {s.population[0].fitness}, digest);
    Exec("COMMIT");
  }

  void Exec(const std::string& sql) {
    ASSERT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db_);
  }

 private:
  sqlite3_stmt* Prepare(const char* sql) {
    sqlite3_stmt* q = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql, -1, &q, nullptr), SQLITE_OK) << sqlite3_errmsg(db_);
    return q;
  }
  void Step(sqlite3_stmt* q) {
    EXPECT_EQ(sqlite3_step(q), SQLITE_DONE) << sqlite3_errmsg(db_);
    sqlite3_finalize(q);
  }
  void Run(const char* sql, std::optional<std::int64_t> i, std::optional<double> d, const std::string& text = "") {
    sqlite3_stmt* q = Prepare(sql);
    if (i) sqlite3_bind_int64(q, 1, *i);
    if (d) sqlite3_bind_double(q, 2, *d);
    if (!text.empty()) sqlite3_bind_text(q, 3, text.c_str(), -1, SQLITE_TRANSIENT);
    Step(q);
  }

  sqlite3* db_ = nullptr;
  Schema1 schema_;
};

// everything a store gives back, as text, so that two readings compare in one assertion
std::string Snapshot(const Store& store) {
  std::string out;
  const auto population = [&out](const evo::Population& p) {
    for (const evo::Individual& x : p) {
      std::string program;
      for (const std::uint8_t b : vm::EncodeProgram(x.program)) program += fmt::format("{:02x}", b);
      out += fmt::format("  {} g{} {} {}+{} {:a} {} {}\n", x.id, x.generation, evo::OriginName(x.origin), x.parent1,
                         x.parent2, x.fitness, x.evaluated, program);
    }
  };
  const ExperimentRecord e = store.Experiment();
  out += fmt::format("experiment {}|{}|{}|{}\n", e.name, e.source_path, e.given, e.resolved);
  out += fmt::format("written_by {}\n", store.Meta("written_by").value_or("-"));
  for (const RunRecord& r : store.Runs()) {
    out += fmt::format("run {} seed {} of {} at {} finished {} best {:a} digest {} evaluations {} hits {}\n", r.run,
                       r.seed, r.generations, r.generation, r.finished, r.best_fitness, r.digest, r.evaluations,
                       r.cache_hits);
    for (const evo::GenerationStats& g : store.Stats(r.run)) {
      out += fmt::format(" generation {} {:a} {:a} {:a} {} {} {} {:a} {:a}\n", g.generation, g.best, g.mean, g.worst,
                         g.evaluations, g.cache_hits, g.simulated_steps, g.wall_seconds, g.busy_seconds);
      out += fmt::format(" population after {}\n", g.generation);
      population(store.PopulationAt(r.run, g.generation));
    }
    if (const std::optional<evo::EvolutionState> s = store.LatestCheckpoint(r.run)) {
      out += fmt::format(" checkpoint {} next {} master {}\n", s->generation, s->next_id, fmt::join(s->master, " "));
      population(s->population);
    }
    out += " individuals\n";
    population(store.Individuals(r.run));
    if (const std::optional<evo::Individual> x = store.FindIndividual(r.run, 12, false)) {
      out += fmt::format(" 12 without program: {:a} {}\n", x->fitness, x->program.size());
    }
  }
  return out;
}

// every file of the folder with its bytes
std::map<std::string, std::string> Files(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& f : fs::directory_iterator(dir)) files[f.path().filename().string()] = Bytes(f.path().string());
  return files;
}

// A store of schema 1, as each earlier sigel wrote it, reads as it is without a byte written; a
// writer migrates it (filling every checksum) and then it reads the same, now verified.
TEST_F(StoreTest, StoresOfSchema1AsEarlierSigelsWroteThemReadTheSameBeforeAndAfterMigrating) {
  for (const Schema1 schema : {Schema1::kFirst, Schema1::kCacheHits, Schema1::kRowChecksums}) {
    SCOPED_TRACE(static_cast<int>(schema));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string db = dir_ + "/sigel.db";
    {
      OldSigel old(db, schema);
      for (int g = 0; g < 3; ++g) old.Save(State(g, static_cast<std::uint64_t>(g) + 1), fmt::format("d{}", g));
    }
    const std::string before = Bytes(db);
    std::string read;
    {
      const Store reader = Store::Open(dir_, false);
      EXPECT_EQ(reader.Meta("schema_version"), "1");
      read = Snapshot(reader);
      const RunRecord run = reader.Runs()[0];
      EXPECT_EQ(run.seed, 0xfedcba9876543210ULL);
      EXPECT_EQ(run.generation, 2);
      EXPECT_EQ(run.digest, "d2");
      EXPECT_EQ(run.evaluations, 18);
      EXPECT_EQ(run.cache_hits, schema == Schema1::kFirst ? 0 : 6);  // a store from before the cache: none
      ASSERT_EQ(reader.Stats(0).size(), 3u);
      EXPECT_EQ(reader.Stats(0)[2].best, 3.0);
      EXPECT_EQ(reader.Stats(0)[2].simulated_steps, 1200);
      const evo::EvolutionState expected = State(2, 3);
      const std::optional<evo::EvolutionState> latest = reader.LatestCheckpoint(0);
      ASSERT_TRUE(latest);
      EXPECT_EQ(latest->master, expected.master);
      EXPECT_EQ(latest->next_id, expected.next_id);
      ExpectSame(latest->population, expected.population);
      ExpectSame(reader.PopulationAt(0, 0), State(0, 1).population);
      EXPECT_EQ(reader.Individuals(0).size(), 18u);
    }
    EXPECT_TRUE(Bytes(db) == before) << "a reader wrote to the database";
    EXPECT_FALSE(fs::exists(db + "-wal") && fs::file_size(db + "-wal") > 0);
    {
      Store writer = Store::Open(dir_, true);
      EXPECT_EQ(writer.Meta("schema_version"), "2");
      EXPECT_EQ(Snapshot(writer), read);
    }
    for (const char* table : {"meta", "experiment", "runs", "generations", "individuals", "checkpoints"}) {
      EXPECT_EQ(Count(db, std::string("SELECT COUNT(*) FROM ") + table + " WHERE checksum IS NULL"), 0) << table;
    }
    EXPECT_EQ(Snapshot(Store::Open(dir_, false)), read);
    // and from here on a changed row is damage
    ExecSql(db, "UPDATE generations SET best = 4.0 WHERE run = 0 AND generation = 2");
    EXPECT_NE(
        Error([&] { Store::Open(dir_, false).Stats(0); }).find("generations row of run 0, generation 2 is damaged"),
        std::string::npos);
  }
}

// a checksum a sigel of schema 1 stored is verified, by a reader and after migrating: the views
// and the migration compute only the missing ones
TEST_F(StoreTest, ChecksumsStoredUnderSchema1AreVerified) {
  fs::create_directories(dir_);
  const std::string db = dir_ + "/sigel.db";
  {
    OldSigel old(db, Schema1::kRowChecksums);
    for (int g = 0; g < 3; ++g) old.Save(State(g, static_cast<std::uint64_t>(g) + 1), "d");
    old.Exec("UPDATE individuals SET fitness = fitness + 1e-9 WHERE id = 23");
    old.Exec("UPDATE checkpoints SET next_id = next_id + 1 WHERE generation = 1");
  }
  const std::string individual = "damaged row: run 0, generation 2, individual 23 does not match its checksum";
  const std::string checkpoint = "damaged row: the checkpoint of run 0, generation 1 does not match its checksum";
  EXPECT_NE(Error([&] { Store::Open(dir_, false).FindIndividual(0, 23); }).find(individual), std::string::npos);
  EXPECT_NE(Error([&] { Store::Open(dir_, false).PopulationAt(0, 1); }).find(checkpoint), std::string::npos);
  EXPECT_EQ(Error([&] { Store::Open(dir_, false).PopulationAt(0, 0); }), "");  // no checksums there yet
  { Store writer = Store::Open(dir_, true); }
  EXPECT_NE(Error([&] { Store::Open(dir_, false).FindIndividual(0, 23); }).find(individual), std::string::npos);
  EXPECT_NE(Error([&] { Store::Open(dir_, false).PopulationAt(0, 1); }).find(checkpoint), std::string::npos);
  EXPECT_EQ(Error([&] { Store::Open(dir_, false).PopulationAt(0, 0); }), "");
}

// the migrations are one transaction: one that fails leaves the store as it was, still of schema 1
TEST_F(StoreTest, AFailedMigrationLeavesTheOldStore) {
  fs::create_directories(dir_);
  const std::string db = dir_ + "/sigel.db";
  {
    OldSigel old(db, Schema1::kFirst);
    for (int g = 0; g < 2; ++g) old.Save(State(g, static_cast<std::uint64_t>(g) + 1), "d");
    // the last table the migration fills refuses it
    old.Exec("CREATE TRIGGER refuse BEFORE UPDATE ON checkpoints BEGIN SELECT RAISE(ABORT, 'refused'); END");
  }
  const std::string read = Snapshot(Store::Open(dir_, false));
  EXPECT_NE(Error([&] { Store::Open(dir_, true); }).find("refused"), std::string::npos);
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM pragma_table_info('meta') WHERE name = 'checksum'"), 0);
  EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM pragma_table_info('generations') WHERE name = 'cache_hits'"), 0);
  const Store reader = Store::Open(dir_, false);
  EXPECT_EQ(reader.Meta("schema_version"), "1");
  EXPECT_EQ(Snapshot(reader), read);
}

// A writer killed before any write statement of the migration (the fault hook, as `sigel resume`
// killed there) leaves a store of schema 1 that reads as before, and the next writer migrates it.
TEST_F(StoreTest, AWriterKilledMidMigrationLeavesTheOldStore) {
  // each death test's child runs this test afresh in a process of its own (so the hook's count
  // starts at 0 there) and must work in this process's folder, hence its name in the environment
  const std::string death_test_style = GTEST_FLAG_GET(death_test_style);
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  ::setenv("SIGEL_STORE_TEST_FOLDER", dir_.c_str(), 0);
  const std::string dir = std::getenv("SIGEL_STORE_TEST_FOLDER");
  const std::string db = dir + "/sigel.db";
  const auto make = [&] {
    fs::remove_all(dir);
    fs::create_directories(dir);
    OldSigel old(db, Schema1::kFirst);
    for (int g = 0; g < 2; ++g) old.Save(State(g, static_cast<std::uint64_t>(g) + 1), "d");
  };
  make();
  const std::string read = Snapshot(Store::Open(dir, false));
  // the writer's statements at opening this store: the journal mode, BEGIN, 7 columns added
  // (cache_hits, 6 checksums), 6 tables' checksums filled, the version, COMMIT
  constexpr int kStatements = 17;
  for (int n = 1; n <= kStatements; ++n) {
    SCOPED_TRACE(n);
    make();
    const std::string last = n == 2 ? "BEGIN IMMEDIATE" : n == kStatements ? "COMMIT" : "";
    EXPECT_EXIT(
        {
          ::setenv("SIGEL_FAULT_AT_STATEMENT", std::to_string(n).c_str(), 1);
          Store::Open(dir, true);
        },
        ::testing::KilledBySignal(SIGKILL), fmt::format("killed before write statement {}: {}", n, last));
    const Store reader = Store::Open(dir, false);
    EXPECT_EQ(reader.Meta("schema_version"), "1");
    EXPECT_EQ(Snapshot(reader), read);
    EXPECT_EQ(Count(db, "SELECT COUNT(*) FROM pragma_table_info('meta') WHERE name = 'checksum'"), 0);
  }
  {
    Store writer = Store::Open(dir, true);
    EXPECT_EQ(writer.Meta("schema_version"), "2");
    EXPECT_EQ(Snapshot(writer), read);
  }
  ::unsetenv("SIGEL_STORE_TEST_FOLDER");
  GTEST_FLAG_SET(death_test_style, death_test_style);
}

// stores that earlier sigels wrote, kept as the store fuzzer's seeds: one of schema 1 (written
// by sigel 0.1.0) and one of schema 2 with copies damaged in one row each
TEST_F(StoreTest, StoresWrittenByEarlierSigelsStillReadAndVerify) {
  const fs::path corpus = fs::path(SIGEL_SOURCE_DIR) / "tests/fuzz/corpus/store";
  const std::string db = dir_ + "/sigel.db";
  const auto open = [&](const char* file) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(corpus / file, db);
  };
  for (const char* file : {"tiny.db", "v2.db"}) {
    SCOPED_TRACE(file);
    open(file);
    const std::string before = Bytes(db);
    std::string read;
    ASSERT_EQ(Error([&] { read = Snapshot(Store::Open(dir_, false)); }), "");
    EXPECT_TRUE(Bytes(db) == before) << "a reader wrote to the database";
    EXPECT_NE(read.find("finished true"), std::string::npos) << read;
    { Store writer = Store::Open(dir_, true); }
    EXPECT_EQ(Snapshot(Store::Open(dir_, false)), read);
  }
  for (const auto& [file, row] : {std::pair<const char*, const char*>{"v2-generations.db", "generations row of run"},
                                  {"v2-meta.db", "meta row"},
                                  {"v2-runs-digest.db", "runs row"},
                                  {"v2-runs-finished.db", "runs row"}}) {
    open(file);
    EXPECT_NE(Error([&] { Snapshot(Store::Open(dir_, false)); }).find(row), std::string::npos) << file;
  }
}

// a store of a later schema is refused by readers and writers alike, naming both versions, and
// left as it is
TEST_F(StoreTest, AStoreOfANewerSchemaIsRefusedUnchanged) {
  { Store::Create(dir_, Experiment(), Runs(), false); }
  SetSchemaVersion(dir_ + "/sigel.db", std::to_string(kSchemaVersion + 1));
  const std::map<std::string, std::string> before = Files(dir_);
  ASSERT_EQ(before.size(), 2u);  // sigel.db and sigel.lock
  const std::string expected =
      fmt::format("{}/sigel.db: schema version {} is newer than this sigel reads ({}); use a newer sigel", dir_,
                  kSchemaVersion + 1, kSchemaVersion);
  for (const bool write : {false, true}) {
    EXPECT_NE(Error([&] { Store::Open(dir_, write); }).find(expected), std::string::npos) << write;
  }
  EXPECT_EQ(Files(dir_), before);
}

}  // namespace
}  // namespace sigel::store
