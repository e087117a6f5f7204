#include "sigel/store/store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/hash.h"
#include "sigel/common/version.h"
#include "sigel/vm/program_binary.h"

namespace sigel::store {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSchema = R"SQL(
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
  evaluations INTEGER, simulated_steps INTEGER, wall_seconds REAL, busy_seconds REAL,
  cache_hits INTEGER NOT NULL DEFAULT 0, PRIMARY KEY (run, generation));
CREATE TABLE individuals (
  run INTEGER NOT NULL, id INTEGER NOT NULL, generation INTEGER NOT NULL, origin TEXT NOT NULL,
  parent1 INTEGER NOT NULL, parent2 INTEGER NOT NULL, fitness REAL NOT NULL, evaluated INTEGER NOT NULL,
  program BLOB NOT NULL, checksum INTEGER, PRIMARY KEY (run, id));
CREATE TABLE checkpoints (
  run INTEGER NOT NULL, generation INTEGER NOT NULL, master BLOB NOT NULL, next_id INTEGER NOT NULL,
  slots BLOB NOT NULL, checksum INTEGER, PRIMARY KEY (run, generation));
)SQL";

// test hook (docs/development.md): with SIGEL_FAULT_AT_STATEMENT=N in the environment the process
// kills itself with SIGKILL just before its N-th write statement, so that a test can crash a run
// at every point where the store writes and prove that each one resumes
void BeforeWrite(const char* what) {
  static const long fault_at = [] {
    const char* v = std::getenv("SIGEL_FAULT_AT_STATEMENT");
    return v != nullptr ? std::atol(v) : 0L;
  }();
  static long count = 0;  // the store is used from one thread
  if (fault_at <= 0 || ++count != fault_at) return;
  std::fprintf(stderr, "sigel: fault injection: killed before write statement %ld: %.60s\n", count, what);
  std::fflush(stderr);
  std::raise(SIGKILL);
}

// SQLite's failure as an InputError naming the database; a full disk or a read-only one says
// what to do, since what is stored is intact (the failed generation is rolled back)
InputError DatabaseError(sqlite3* db, const std::string& path, const std::string& text) {
  const std::string dir = fs::path(path).parent_path().string();
  switch (sqlite3_errcode(db)) {
    case SQLITE_FULL:
      return InputError(
          fmt::format("{}: the disk is full ({}); what is stored is intact: free some space, then sigel resume {}",
                      path, text, dir));
    case SQLITE_READONLY:
      return InputError(fmt::format("{}: cannot write: the database or its folder is read-only ({})", path, text));
    default:
      return InputError(fmt::format("{}: database error: {}", path, text));
  }
}

// a prepared statement; every failure becomes an InputError naming the database
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path), sql_(sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) Fail();
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt_); }

  Statement& Bind(int i, std::int64_t v) {
    Check(sqlite3_bind_int64(stmt_, i, v));
    return *this;
  }
  Statement& Bind(int i, int v) { return Bind(i, static_cast<std::int64_t>(v)); }
  Statement& Bind(int i, double v) {
    Check(sqlite3_bind_double(stmt_, i, v));
    return *this;
  }
  Statement& Bind(int i, const std::string& v) {
    Check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& BindBlob(int i, const void* data, std::size_t size) {
    Check(sqlite3_bind_blob(stmt_, i, data, static_cast<int>(size), SQLITE_TRANSIENT));
    return *this;
  }
  // true while there is a row
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) Fail();
    return false;
  }
  // executes a write and makes the statement ready for the next bindings
  void Run() {
    BeforeWrite(sql_);
    Step();
    Reset();
  }
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  std::int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  bool Null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  double Real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::string Text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p != nullptr ? reinterpret_cast<const char*>(p) : "";
  }
  std::vector<std::uint8_t> Blob(int col) const {
    const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, col));
    const int n = sqlite3_column_bytes(stmt_, col);
    return p != nullptr ? std::vector<std::uint8_t>(p, p + n) : std::vector<std::uint8_t>{};
  }

 private:
  void Check(int rc) const {
    if (rc != SQLITE_OK) Fail();
  }
  [[noreturn]] void Fail() const { throw DatabaseError(db_, path_, sqlite3_errmsg(db_)); }

  sqlite3* db_;
  const std::string& path_;
  const char* sql_;
  sqlite3_stmt* stmt_ = nullptr;
};

void Exec(sqlite3* db, const std::string& path, const char* sql) {
  BeforeWrite(sql);
  char* message = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message != nullptr ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    throw DatabaseError(db, path, text);
  }
}

std::string DbPath(const std::string& dir) { return (fs::path(dir) / "sigel.db").string(); }

// A row's checksum: FNV-1a 64 over its fields, so that a changed byte anywhere in a stored
// program or checkpoint is an error naming the row rather than a silently different result.
class RowHash {
 public:
  RowHash& Add(std::int64_t v) {
    std::uint8_t b[8];
    for (int k = 0; k < 8; ++k) b[k] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * k));
    h_ = Fnv1a64(b, h_);
    return *this;
  }
  RowHash& Add(double v) {
    std::int64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    return Add(bits);
  }
  RowHash& Add(std::span<const std::uint8_t> bytes) {
    Add(static_cast<std::int64_t>(bytes.size()));
    h_ = Fnv1a64(bytes, h_);
    return *this;
  }
  RowHash& Add(std::string_view text) {
    Add(static_cast<std::int64_t>(text.size()));
    h_ = Fnv1a64(text, h_);
    return *this;
  }
  // as SQLite stores it (a signed integer)
  std::int64_t value() const { return static_cast<std::int64_t>(h_); }

 private:
  std::uint64_t h_ = kFnvOffset;
};

std::int64_t IndividualChecksum(int run, std::uint64_t id, int generation, std::string_view origin,
                                std::uint64_t parent1, std::uint64_t parent2, double fitness, bool evaluated,
                                std::span<const std::uint8_t> program) {
  return RowHash()
      .Add(static_cast<std::int64_t>(run))
      .Add(static_cast<std::int64_t>(id))
      .Add(static_cast<std::int64_t>(generation))
      .Add(origin)
      .Add(static_cast<std::int64_t>(parent1))
      .Add(static_cast<std::int64_t>(parent2))
      .Add(fitness)
      .Add(static_cast<std::int64_t>(evaluated ? 1 : 0))
      .Add(program)
      .value();
}

std::int64_t CheckpointChecksum(int run, int generation, std::span<const std::uint8_t> master, std::uint64_t next_id,
                                std::span<const std::uint8_t> slots) {
  return RowHash()
      .Add(static_cast<std::int64_t>(run))
      .Add(static_cast<std::int64_t>(generation))
      .Add(master)
      .Add(static_cast<std::int64_t>(next_id))
      .Add(slots)
      .value();
}

std::vector<std::uint8_t> EncodeIds(const evo::Population& population) {
  std::vector<std::uint8_t> out(population.size() * 8);
  for (std::size_t i = 0; i < population.size(); ++i) {
    for (int k = 0; k < 8; ++k)
      out[i * 8 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(population[i].id >> (8 * k));
  }
  return out;
}

evo::Origin OriginFromName(const std::string& name, const std::string& path) {
  for (evo::Origin o : {evo::Origin::kRandom, evo::Origin::kImport, evo::Origin::kReproduction, evo::Origin::kMutation,
                        evo::Origin::kCrossover}) {
    if (evo::OriginName(o) == name) return o;
  }
  throw InputError(fmt::format("{}: corrupt individual: unknown origin '{}'", path, name));
}

}  // namespace

// --- the folder lock ----------------------------------------------------------

// Both the folder itself and DIR/sigel.lock are locked: deleting the file does not let a second
// writer in, and the file still works where a file system cannot lock a folder.
struct Store::Lock {
  explicit Lock(const std::string& dir) {
    folder = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (folder < 0) throw InputError(fmt::format("{}: cannot open the output folder", dir));
    if (::flock(folder, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
      ::close(folder);
      throw InputError(fmt::format("{}: in use by another sigel process (it holds the folder's lock)", dir));
    }
    const std::string file = (fs::path(dir) / "sigel.lock").string();
    fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      const int error = errno;
      ::close(folder);
      throw InputError(
          fmt::format("{}: cannot create the lock file ({}){}", file, std::strerror(error),
                      error == EROFS || error == EACCES ? "; a writer needs a writable output folder" : ""));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      ::close(folder);
      throw InputError(fmt::format("{}: in use by another sigel process (it holds {})", dir, file));
    }
  }
  Lock(const Lock&) = delete;
  Lock& operator=(const Lock&) = delete;
  ~Lock() {  // closing releases the locks; so does the process's death
    ::close(fd);
    ::close(folder);
  }
  int folder = -1;
  int fd = -1;
};

Store::Store(Store&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)),
      path_(std::move(other.path_)),
      has_cache_hits_(other.has_cache_hits_),
      has_checksums_(other.has_checksums_),
      saved_(other.saved_),
      lock_(std::move(other.lock_)) {}

Store& Store::operator=(Store&& other) noexcept {
  if (this != &other) {
    sqlite3_close(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
    has_cache_hits_ = other.has_cache_hits_;
    has_checksums_ = other.has_checksums_;
    saved_ = other.saved_;
    lock_ = std::move(other.lock_);
  }
  return *this;
}

Store::~Store() { sqlite3_close(db_); }

Store Store::Create(const std::string& dir, const ExperimentRecord& experiment, const std::vector<RunRecord>& runs,
                    bool replace) {
  fs::create_directories(dir);
  Store s;
  s.path_ = DbPath(dir);
  s.lock_ = std::make_unique<Lock>(dir);
  if (fs::exists(s.path_)) {
    if (!replace) {
      throw InputError(
          fmt::format("{}: already holds an experiment's results; choose another --out or add --force", dir));
    }
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(s.path_ + suffix);
  }
  // built under a temporary name and renamed: the folder holds a complete database or none
  const std::string tmp = s.path_ + ".new";
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(tmp + suffix);
  {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(tmp.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
      sqlite3_close(db);
      throw InputError(fmt::format("{}: cannot create the database", tmp));
    }
    Store builder;
    builder.db_ = db;
    builder.path_ = tmp;
    Exec(db, tmp, "BEGIN");
    Exec(db, tmp, kSchema);
    Statement meta(db, tmp, "INSERT INTO meta (key, value) VALUES (?, ?)");
    meta.Bind(1, std::string("schema_version")).Bind(2, std::to_string(kSchemaVersion)).Run();
    meta.Bind(1, std::string("written_by")).Bind(2, VersionLine()).Run();
    Statement e(db, tmp, "INSERT INTO experiment (id, name, source_path, given, resolved) VALUES (1, ?, ?, ?, ?)");
    e.Bind(1, experiment.name)
        .Bind(2, experiment.source_path)
        .Bind(3, experiment.given)
        .Bind(4, experiment.resolved)
        .Run();
    Statement r(db, tmp, "INSERT INTO runs (run, seed, generations) VALUES (?, ?, ?)");
    for (const RunRecord& run : runs) {
      r.Bind(1, run.run).Bind(2, static_cast<std::int64_t>(run.seed)).Bind(3, run.generations).Run();
    }
    Exec(db, tmp, "COMMIT");
  }
  fs::rename(tmp, s.path_);
  if (sqlite3_open_v2(s.path_.c_str(), &s.db_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    throw InputError(fmt::format("{}: cannot open the database", s.path_));
  }
  Exec(s.db_, s.path_, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;");
  return s;
}

Store Store::Open(const std::string& dir, bool write) {
  Store s;
  s.path_ = DbPath(dir);
  if (!fs::is_regular_file(s.path_) && fs::exists(s.path_ + ".new")) {
    throw InputError(
        fmt::format("{}: holds no finished database: sigel run was stopped while creating it, before anything was "
                    "computed; start it again with sigel run EXPERIMENT --out {}",
                    dir, dir));
  }
  if (!fs::is_regular_file(s.path_)) {
    throw InputError(fmt::format("{}: no sigel database here (not an output folder of sigel run)", dir));
  }
  if (write) s.lock_ = std::make_unique<Lock>(dir);
  const int flags = write ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(s.path_.c_str(), &s.db_, flags, nullptr) != SQLITE_OK) {
    throw InputError(fmt::format("{}: cannot open the database: {}", s.path_, sqlite3_errmsg(s.db_)));
  }
  sqlite3_busy_timeout(s.db_, 5000);
  // the first read tells a database from any other file
  std::string version;
  try {
    Statement q(s.db_, s.path_, "SELECT value FROM meta WHERE key = 'schema_version'");
    if (q.Step()) version = q.Text(0);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: not a readable sigel database ({})", s.path_,
                                 std::string(e.what()).substr(s.path_.size() + 2)));
  }
  if (version.empty()) throw InputError(fmt::format("{}: not a sigel database (no schema version)", s.path_));
  const int v = std::atoi(version.c_str());
  if (v > kSchemaVersion) {
    throw InputError(fmt::format("{}: schema version {} is newer than this sigel reads ({}); use a newer sigel",
                                 s.path_, version, kSchemaVersion));
  }
  if (v < kSchemaVersion) {
    throw InputError(
        fmt::format("{}: schema version {} is older than this sigel reads ({})", s.path_, version, kSchemaVersion));
  }
  if (write) Exec(s.db_, s.path_, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;");
  // cache_hits came later within schema version 1: a writer adds it, a reader reads 0
  {
    Statement q(s.db_, s.path_, "SELECT COUNT(*) FROM pragma_table_info('generations') WHERE name = 'cache_hits'");
    s.has_cache_hits_ = q.Step() && q.Int(0) > 0;
  }
  if (!s.has_cache_hits_ && write) {
    Exec(s.db_, s.path_, "ALTER TABLE generations ADD COLUMN cache_hits INTEGER NOT NULL DEFAULT 0");
    s.has_cache_hits_ = true;
  }
  // so did the rows' checksums: older rows have none (NULL) and are read unverified
  {
    Statement q(s.db_, s.path_, "SELECT COUNT(*) FROM pragma_table_info('checkpoints') WHERE name = 'checksum'");
    s.has_checksums_ = q.Step() && q.Int(0) > 0;
  }
  if (!s.has_checksums_ && write) {
    Exec(s.db_, s.path_,
         "ALTER TABLE individuals ADD COLUMN checksum INTEGER; ALTER TABLE checkpoints ADD COLUMN checksum INTEGER");
    s.has_checksums_ = true;
  }
  // quick_check answers with rows: "ok", or one per problem found
  Statement check(s.db_, s.path_, "PRAGMA quick_check");
  const std::string verdict = check.Step() ? check.Text(0) : "no answer";
  if (verdict != "ok") {
    throw InputError(fmt::format("{}: the database is damaged ({}); restore it from a copy", s.path_, verdict));
  }
  return s;
}

ExperimentRecord Store::Experiment() const {
  Statement q(db_, path_, "SELECT name, source_path, given, resolved FROM experiment WHERE id = 1");
  if (!q.Step()) throw InputError(fmt::format("{}: the database holds no experiment", path_));
  return {q.Text(0), q.Text(1), q.Text(2), q.Text(3)};
}

std::optional<std::string> Store::Meta(const std::string& key) const {
  Statement q(db_, path_, "SELECT value FROM meta WHERE key = ?");
  q.Bind(1, key);
  if (!q.Step()) return std::nullopt;
  return q.Text(0);
}

void Store::SetMeta(const std::string& key, const std::string& value) {
  Statement q(db_, path_, "INSERT INTO meta (key, value) VALUES (?, ?) ON CONFLICT (key) DO UPDATE SET value = ?");
  q.Bind(1, key).Bind(2, value).Bind(3, value).Run();
}

std::vector<RunRecord> Store::Runs() const {
  std::vector<RunRecord> runs;
  const std::string sql = fmt::format(
      "SELECT run, seed, generations, generation, finished, best_fitness, digest, "
      "(SELECT COALESCE(SUM(evaluations), 0) FROM generations g WHERE g.run = runs.run), "
      "(SELECT COALESCE(SUM({}), 0) FROM generations g WHERE g.run = runs.run) FROM runs ORDER BY run",
      has_cache_hits_ ? "cache_hits" : "0");
  Statement q(db_, path_, sql.c_str());
  while (q.Step()) {
    runs.push_back({static_cast<int>(q.Int(0)), static_cast<std::uint64_t>(q.Int(1)), static_cast<int>(q.Int(2)),
                    static_cast<int>(q.Int(3)), q.Int(4) != 0, q.Real(5), q.Text(6), q.Int(7), q.Int(8)});
  }
  return runs;
}

std::vector<evo::GenerationStats> Store::Stats(int run) const {
  std::vector<evo::GenerationStats> out;
  const std::string sql = fmt::format(
      "SELECT generation, best, mean, worst, evaluations, {}, simulated_steps, wall_seconds, busy_seconds "
      "FROM generations WHERE run = ? ORDER BY generation",
      has_cache_hits_ ? "cache_hits" : "0");
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run);
  while (q.Step()) {
    out.push_back({static_cast<int>(q.Int(0)), q.Real(1), q.Real(2), q.Real(3), q.Int(4), q.Int(5), q.Int(6), q.Real(7),
                   q.Real(8)});
  }
  return out;
}

namespace {

// the columns ReadIndividual reads; a database from before checksums reads NULL for them
std::string IndividualColumns(bool checksums, bool program = true) {
  return fmt::format("generation, origin, parent1, parent2, fitness, evaluated, {}, {}",
                     // an empty program's bytes in place of the blob
                     program ? "program" : "x'5347500100000000'", checksums ? "checksum" : "NULL");
}

// individual `id` of `run` from a row of IndividualColumns (starting at column `c`), its
// checksum verified when the row has one and the program was read
evo::Individual ReadIndividual(const Statement& q, int c, int run, std::uint64_t id, const std::string& path,
                               bool program = true) {
  evo::Individual x;
  x.id = id;
  x.generation = static_cast<int>(q.Int(c));
  const std::string origin = q.Text(c + 1);
  x.origin = OriginFromName(origin, path);
  x.parent1 = static_cast<std::uint64_t>(q.Int(c + 2));
  x.parent2 = static_cast<std::uint64_t>(q.Int(c + 3));
  x.fitness = q.Real(c + 4);
  x.evaluated = q.Int(c + 5) != 0;
  const std::vector<std::uint8_t> bytes = q.Blob(c + 6);
  if (program && !q.Null(c + 7) &&
      q.Int(c + 7) !=
          IndividualChecksum(run, id, x.generation, origin, x.parent1, x.parent2, x.fitness, x.evaluated, bytes)) {
    throw InputError(fmt::format(
        "{}: damaged row: run {}, generation {}, individual {} does not match its checksum; restore the database "
        "from a copy",
        path, run, x.generation, id));
  }
  x.program = vm::DecodeProgramBytes(bytes, fmt::format("{}: individual {}", path, id));
  return x;
}

// the individuals a checkpoint's slot list names, in slot order
evo::Population ReadSlots(sqlite3* db, const std::string& path, bool checksums, int run, int generation,
                          const std::vector<std::uint8_t>& slots) {
  if (slots.size() % 8 != 0) {
    throw InputError(fmt::format("{}: corrupt checkpoint of run {} generation {}", path, run, generation));
  }
  evo::Population population;
  const std::string sql =
      fmt::format("SELECT {} FROM individuals WHERE run = ? AND id = ?", IndividualColumns(checksums));
  Statement ind(db, path, sql.c_str());
  for (std::size_t i = 0; i < slots.size(); i += 8) {
    std::uint64_t id = 0;
    for (std::size_t k = 0; k < 8; ++k) id |= static_cast<std::uint64_t>(slots[i + k]) << (8 * k);
    ind.Bind(1, run).Bind(2, static_cast<std::int64_t>(id));
    if (!ind.Step()) {
      throw InputError(
          fmt::format("{}: generation {} of run {} names missing individual {}", path, generation, run, id));
    }
    population.push_back(ReadIndividual(ind, 0, run, id, path));
    ind.Reset();
  }
  return population;
}

}  // namespace

std::vector<evo::Individual> Store::Individuals(int run) const {
  std::vector<evo::Individual> out;
  const std::string sql =
      fmt::format("SELECT id, {} FROM individuals WHERE run = ? ORDER BY id", IndividualColumns(has_checksums_));
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run);
  while (q.Step()) out.push_back(ReadIndividual(q, 1, run, static_cast<std::uint64_t>(q.Int(0)), path_));
  return out;
}

std::optional<evo::Individual> Store::FindIndividual(int run, std::uint64_t id, bool program) const {
  const std::string sql =
      fmt::format("SELECT {} FROM individuals WHERE run = ? AND id = ?", IndividualColumns(has_checksums_, program));
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run).Bind(2, static_cast<std::int64_t>(id));
  if (!q.Step()) return std::nullopt;
  return ReadIndividual(q, 0, run, id, path_, program);
}

std::optional<evo::EvolutionState> Store::LatestCheckpoint(int run) const {
  const std::string sql = fmt::format(
      "SELECT generation, master, next_id, slots, {} FROM checkpoints WHERE run = ? ORDER BY generation DESC LIMIT 1",
      has_checksums_ ? "checksum" : "NULL");
  Statement q(db_, path_, sql.c_str());
  q.Bind(1, run);
  if (!q.Step()) return std::nullopt;
  evo::EvolutionState state;
  state.generation = static_cast<int>(q.Int(0));
  const std::vector<std::uint8_t> master = q.Blob(1);
  if (master.size() != sizeof(state.master)) {
    throw InputError(fmt::format("{}: corrupt checkpoint of run {} generation {}", path_, run, state.generation));
  }
  std::memcpy(state.master.data(), master.data(), master.size());
  state.next_id = static_cast<std::uint64_t>(q.Int(2));
  const std::vector<std::uint8_t> slots = q.Blob(3);
  if (!q.Null(4) && q.Int(4) != CheckpointChecksum(run, state.generation, master, state.next_id, slots)) {
    throw InputError(
        fmt::format("{}: damaged row: the checkpoint of run {}, generation {} does not match its checksum; restore the "
                    "database from a copy",
                    path_, run, state.generation));
  }
  state.population = ReadSlots(db_, path_, has_checksums_, run, state.generation, slots);
  return state;
}

evo::Population Store::PopulationAt(int run, int generation) const {
  if (generation < 0) {
    std::optional<evo::EvolutionState> state = LatestCheckpoint(run);
    if (!state) throw InputError(fmt::format("{}: run {} has no stored generation yet", path_, run));
    return state->population;
  }
  const std::string sql =
      fmt::format("SELECT slots, master, next_id, {} FROM checkpoints WHERE run = ? AND generation = ?",
                  has_checksums_ ? "checksum" : "NULL");
  Statement c(db_, path_, sql.c_str());
  c.Bind(1, run).Bind(2, generation);
  if (!c.Step()) throw InputError(fmt::format("{}: run {} has no generation {}", path_, run, generation));
  const std::vector<std::uint8_t> slots = c.Blob(0);
  if (!c.Null(3) &&
      c.Int(3) != CheckpointChecksum(run, generation, c.Blob(1), static_cast<std::uint64_t>(c.Int(2)), slots)) {
    throw InputError(
        fmt::format("{}: damaged row: the checkpoint of run {}, generation {} does not match its checksum; restore the "
                    "database from a copy",
                    path_, run, generation));
  }
  return ReadSlots(db_, path_, has_checksums_, run, generation, slots);
}

void Store::SaveGeneration(int run, const evo::GenerationStats& s, const std::vector<evo::Individual>& created,
                           const evo::EvolutionState& state, const evo::Individual& best, const std::string& digest,
                           bool finished) {
  Exec(db_, path_, "BEGIN IMMEDIATE");
  try {
    Statement g(db_, path_,
                "INSERT INTO generations (run, generation, best, mean, worst, evaluations, simulated_steps, "
                "wall_seconds, busy_seconds, cache_hits) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    g.Bind(1, run).Bind(2, s.generation).Bind(3, s.best).Bind(4, s.mean).Bind(5, s.worst);
    g.Bind(6, s.evaluations).Bind(7, s.simulated_steps).Bind(8, s.wall_seconds).Bind(9, s.busy_seconds);
    g.Bind(10, s.cache_hits).Run();
    Statement ind(
        db_, path_,
        "INSERT INTO individuals (run, id, generation, origin, parent1, parent2, fitness, evaluated, program, "
        "checksum) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const evo::Individual& x : created) {
      const std::vector<std::uint8_t> bytes = vm::EncodeProgram(x.program);
      const std::string origin(evo::OriginName(x.origin));
      ind.Bind(1, run).Bind(2, static_cast<std::int64_t>(x.id)).Bind(3, x.generation);
      ind.Bind(4, origin);
      ind.Bind(5, static_cast<std::int64_t>(x.parent1)).Bind(6, static_cast<std::int64_t>(x.parent2));
      ind.Bind(7, x.fitness).Bind(8, x.evaluated ? 1 : 0).BindBlob(9, bytes.data(), bytes.size());
      ind.Bind(10,
               IndividualChecksum(run, x.id, x.generation, origin, x.parent1, x.parent2, x.fitness, x.evaluated, bytes))
          .Run();
    }
    const std::vector<std::uint8_t> slots = EncodeIds(state.population);
    const std::span<const std::uint8_t> master(reinterpret_cast<const std::uint8_t*>(state.master.data()),
                                               sizeof(state.master));
    Statement c(
        db_, path_,
        "INSERT INTO checkpoints (run, generation, master, next_id, slots, checksum) VALUES (?, ?, ?, ?, ?, ?)");
    c.Bind(1, run).Bind(2, state.generation).BindBlob(3, master.data(), master.size());
    c.Bind(4, static_cast<std::int64_t>(state.next_id)).BindBlob(5, slots.data(), slots.size());
    c.Bind(6, CheckpointChecksum(run, state.generation, master, state.next_id, slots)).Run();
    Statement r(db_, path_, "UPDATE runs SET generation = ?, finished = ?, best_fitness = ?, digest = ? WHERE run = ?");
    r.Bind(1, state.generation).Bind(2, finished ? 1 : 0).Bind(3, best.fitness).Bind(4, digest).Bind(5, run).Run();
    Exec(db_, path_, "COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  // into the database file itself now and then, so that a lost -wal file loses little; passive:
  // a reader (the dashboard) is never waited for, what it still reads waits for the next time
  if (++saved_ % kCheckpointEvery == 0) {
    sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
  }
}

}  // namespace sigel::store
