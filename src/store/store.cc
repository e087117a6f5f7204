#include "sigel/store/store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iterator>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <variant>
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
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL, checksum INTEGER);
CREATE TABLE experiment (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  name TEXT NOT NULL, source_path TEXT NOT NULL, given TEXT NOT NULL, resolved TEXT NOT NULL, checksum INTEGER);
CREATE TABLE runs (
  run INTEGER PRIMARY KEY, seed INTEGER NOT NULL, generations INTEGER NOT NULL,
  generation INTEGER NOT NULL DEFAULT -1, finished INTEGER NOT NULL DEFAULT 0,
  best_fitness REAL, digest TEXT, checksum INTEGER);
CREATE TABLE generations (
  run INTEGER NOT NULL, generation INTEGER NOT NULL, best REAL, mean REAL, worst REAL,
  evaluations INTEGER, simulated_steps INTEGER, wall_seconds REAL, busy_seconds REAL,
  cache_hits INTEGER NOT NULL DEFAULT 0, checksum INTEGER, PRIMARY KEY (run, generation));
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

// a new database is built under this name beside DIR/sigel.db and renamed once complete
constexpr const char* kBuildingSuffix = ".new";

// SQLite's failure as an InputError naming the database; a full disk or a read-only one says
// what to do, since what is stored is intact (the failed generation is rolled back). A database
// still being built holds nothing to resume: the run starts again.
InputError DatabaseError(sqlite3* db, const std::string& path, const std::string& text) {
  const std::string dir = fs::path(path).parent_path().string();
  switch (sqlite3_errcode(db)) {
    case SQLITE_FULL:
      if (path.ends_with(kBuildingSuffix)) {
        return InputError(fmt::format(
            "{}: the disk is full ({}); nothing was stored yet: free some space, then start again with sigel run "
            "EXPERIMENT --out {}",
            path, text, dir));
      }
      return InputError(
          fmt::format("{}: the disk is full ({}); what is stored is intact: free some space, then sigel resume {}",
                      path, text, dir));
    case SQLITE_READONLY:
      return InputError(fmt::format("{}: cannot write: the database or its folder is read-only ({})", path, text));
    default:
      return InputError(fmt::format("{}: database error: {}", path, text));
  }
}

// one field of a row as SQLite stores it (the decision tables hold no blobs)
using Field = std::variant<std::nullptr_t, std::int64_t, double, std::string>;

// a prepared statement; every failure becomes an InputError naming the database
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path), sql_(sql) {
    sqlite3_stmt* stmt = nullptr;
    const int rc = sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
    stmt_.reset(stmt);
    if (rc != SQLITE_OK) Fail();
  }
  Statement(sqlite3* db, const std::string& path, const std::string& sql) : Statement(db, path, sql.c_str()) {}
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, std::int64_t v) {
    Check(sqlite3_bind_int64(stmt_.get(), i, v));
    return *this;
  }
  Statement& Bind(int i, int v) { return Bind(i, static_cast<std::int64_t>(v)); }
  Statement& Bind(int i, double v) {
    Check(sqlite3_bind_double(stmt_.get(), i, v));
    return *this;
  }
  Statement& Bind(int i, const std::string& v) {
    Check(sqlite3_bind_text(stmt_.get(), i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& Bind(int i, const Field& f) {
    if (const auto* v = std::get_if<std::int64_t>(&f)) return Bind(i, *v);
    if (const auto* v = std::get_if<double>(&f)) return Bind(i, *v);
    if (const auto* v = std::get_if<std::string>(&f)) return Bind(i, *v);
    Check(sqlite3_bind_null(stmt_.get(), i));
    return *this;
  }
  // the fields as parameters 1..n
  Statement& BindRow(const std::vector<Field>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) Bind(static_cast<int>(i) + 1, fields[i]);
    return *this;
  }
  Statement& BindBlob(int i, const void* data, std::size_t size) {
    Check(sqlite3_bind_blob(stmt_.get(), i, data, static_cast<int>(size), SQLITE_TRANSIENT));
    return *this;
  }
  // true while there is a row
  bool Step() {
    const int rc = sqlite3_step(stmt_.get());
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) Fail();
    return false;
  }
  // executes a write and makes the statement ready for the next bindings
  void Run() {
    BeforeWrite(sql_.c_str());
    Step();
    Reset();
  }
  void Reset() {
    sqlite3_reset(stmt_.get());
    sqlite3_clear_bindings(stmt_.get());
  }
  std::int64_t Int(int col) const { return sqlite3_column_int64(stmt_.get(), col); }
  bool Null(int col) const { return sqlite3_column_type(stmt_.get(), col) == SQLITE_NULL; }
  int Type(int col) const { return sqlite3_column_type(stmt_.get(), col); }
  double Real(int col) const { return sqlite3_column_double(stmt_.get(), col); }
  std::string Text(int col) const {
    const auto* p = sqlite3_column_text(stmt_.get(), col);
    return p != nullptr ? reinterpret_cast<const char*>(p) : "";
  }
  std::vector<std::uint8_t> Blob(int col) const {
    const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_.get(), col));
    const int n = sqlite3_column_bytes(stmt_.get(), col);
    return p != nullptr ? std::vector<std::uint8_t>(p, p + n) : std::vector<std::uint8_t>{};
  }

 private:
  void Check(int rc) const {
    if (rc != SQLITE_OK) Fail();
  }
  [[noreturn]] void Fail() const { throw DatabaseError(db_, path_, sqlite3_errmsg(db_)); }

  sqlite3* db_;
  const std::string& path_;
  std::string sql_;  // a copy: the text may be a temporary (fmt::format), and the fault hook prints it
  struct Finalize {
    void operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }
  };
  std::unique_ptr<sqlite3_stmt, Finalize> stmt_;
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

// A decision row's checksum (schema 2): FNV-1a 64 over each field's SQLite type code and value,
// so that a flipped bit anywhere in the row, or a field read back as another type, is an error
// naming the row instead of a run silently finished, a wrong best or a wrong digest.
std::int64_t FieldsChecksum(const std::vector<Field>& fields) {
  RowHash h;
  for (const Field& f : fields) {
    if (const auto* v = std::get_if<std::int64_t>(&f)) {
      h.Add(std::int64_t{SQLITE_INTEGER}).Add(*v);
    } else if (const auto* d = std::get_if<double>(&f); d != nullptr && !std::isnan(*d)) {
      h.Add(std::int64_t{SQLITE_FLOAT}).Add(*d);
    } else if (const auto* t = std::get_if<std::string>(&f)) {
      h.Add(std::int64_t{SQLITE_TEXT}).Add(std::string_view(*t));
    } else {
      h.Add(std::int64_t{SQLITE_NULL});  // SQLite stores a NaN as NULL
    }
  }
  return h.value();
}

// columns 0..n-1 of the current row as stored (a blob where text belongs reads as its bytes)
std::vector<Field> ReadFields(const Statement& q, int n) {
  std::vector<Field> fields;
  for (int c = 0; c < n; ++c) {
    switch (q.Type(c)) {
      case SQLITE_INTEGER:
        fields.emplace_back(q.Int(c));
        break;
      case SQLITE_FLOAT:
        fields.emplace_back(q.Real(c));
        break;
      case SQLITE_NULL:
        fields.emplace_back(nullptr);
        break;
      default:
        fields.emplace_back(q.Text(c));
    }
  }
  return fields;
}

// The checksums as SQL functions, for the migrations and a reader's views of an older database
// (below): each reads its arguments as the reads above read a row's columns (text up to a NUL, as
// Statement::Text), so that a checksum computed in SQL is the one C++ computes and verifies.
std::string_view TextOf(sqlite3_value* v) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_value_text(v));
  return p != nullptr ? std::string_view(p) : std::string_view();
}
std::span<const std::uint8_t> BlobOf(sqlite3_value* v) {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_value_blob(v));
  return {p, p != nullptr ? static_cast<std::size_t>(sqlite3_value_bytes(v)) : 0};
}

// sigel_fields_checksum(field, ...): FieldsChecksum, each field as ReadFields reads it
void FieldsChecksumSql(sqlite3_context* context, int argc, sqlite3_value** argv) {
  try {
    std::vector<Field> fields;
    for (int i = 0; i < argc; ++i) {
      switch (sqlite3_value_type(argv[i])) {
        case SQLITE_INTEGER:
          fields.emplace_back(sqlite3_value_int64(argv[i]));
          break;
        case SQLITE_FLOAT:
          fields.emplace_back(sqlite3_value_double(argv[i]));
          break;
        case SQLITE_NULL:
          fields.emplace_back(nullptr);
          break;
        default:
          fields.emplace_back(std::string(TextOf(argv[i])));
      }
    }
    sqlite3_result_int64(context, FieldsChecksum(fields));
  } catch (const std::bad_alloc&) {
    sqlite3_result_error_nomem(context);
  }
}

// sigel_individual_checksum(run, id, generation, origin, parent1, parent2, fitness, evaluated, program)
void IndividualChecksumSql(sqlite3_context* context, int /*argc*/, sqlite3_value** argv) {
  const auto integer = [argv](int i) { return sqlite3_value_int64(argv[i]); };
  sqlite3_result_int64(
      context, IndividualChecksum(static_cast<int>(integer(0)), static_cast<std::uint64_t>(integer(1)),
                                  static_cast<int>(integer(2)), TextOf(argv[3]), static_cast<std::uint64_t>(integer(4)),
                                  static_cast<std::uint64_t>(integer(5)), sqlite3_value_double(argv[6]),
                                  integer(7) != 0, BlobOf(argv[8])));
}

// sigel_checkpoint_checksum(run, generation, master, next_id, slots)
void CheckpointChecksumSql(sqlite3_context* context, int /*argc*/, sqlite3_value** argv) {
  sqlite3_result_int64(context, CheckpointChecksum(static_cast<int>(sqlite3_value_int64(argv[0])),
                                                   static_cast<int>(sqlite3_value_int64(argv[1])), BlobOf(argv[2]),
                                                   static_cast<std::uint64_t>(sqlite3_value_int64(argv[3])),
                                                   BlobOf(argv[4])));
}

void RegisterChecksums(sqlite3* db, const std::string& path) {
  using Function = void (*)(sqlite3_context*, int, sqlite3_value**);
  for (const auto& [name, argc, function] : {std::tuple<const char*, int, Function>{"sigel_fields_checksum", -1,
                                                                                     FieldsChecksumSql},
                                             {"sigel_individual_checksum", 9, IndividualChecksumSql},
                                             {"sigel_checkpoint_checksum", 5, CheckpointChecksumSql}}) {
    if (sqlite3_create_function(db, name, argc, SQLITE_UTF8 | SQLITE_DETERMINISTIC, nullptr, function, nullptr,
                                nullptr) != SQLITE_OK) {
      throw DatabaseError(db, path, sqlite3_errmsg(db));
    }
  }
}

// A table of the newest schema: its fields (every column but the last, `checksum`) in checksum
// order, and the SQL function (RegisterChecksums) that computes a row's checksum from them. The
// first four drive decisions (resume, status, report) and are checksummed by FieldsChecksum.
struct Table {
  const char* name;
  const char* fields;
  int count;
  const char* checksum;
};
constexpr Table kMetaTable{"meta", "key, value", 2, "sigel_fields_checksum"};
constexpr Table kExperimentTable{"experiment", "id, name, source_path, given, resolved", 5, "sigel_fields_checksum"};
constexpr Table kRunsTable{"runs", "run, seed, generations, generation, finished, best_fitness, digest", 7,
                           "sigel_fields_checksum"};
constexpr Table kGenerationsTable{
    "generations",
    "run, generation, best, mean, worst, evaluations, simulated_steps, wall_seconds, busy_seconds, cache_hits", 10,
    "sigel_fields_checksum"};
constexpr Table kIndividualsTable{"individuals",
                                  "run, id, generation, origin, parent1, parent2, fitness, evaluated, program", 9,
                                  "sigel_individual_checksum"};
constexpr Table kCheckpointsTable{"checkpoints", "run, generation, master, next_id, slots", 5,
                                  "sigel_checkpoint_checksum"};
constexpr Table kTables[] = {kMetaTable,        kExperimentTable,  kRunsTable,
                             kGenerationsTable, kIndividualsTable, kCheckpointsTable};

InputError Damaged(const std::string& path, const std::string& row) {
  return InputError(
      fmt::format("{}: {} is damaged (checksum mismatch); restore the database from a copy", path, row));
}

// a decision row read as its fields, then its checksum; a row without one is damaged too
void VerifyRow(const Statement& q, int n, const std::string& path, const std::function<std::string()>& row) {
  if (q.Null(n) || q.Int(n) != FieldsChecksum(ReadFields(q, n))) throw Damaged(path, row());
}

// "?, " for each of n parameters
std::string Placeholders(int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += "?, ";
  return out;
}

// a new decision row with its checksum
void InsertRow(sqlite3* db, const std::string& path, const Table& t, const std::vector<Field>& fields) {
  Statement q(db, path,
              fmt::format("INSERT INTO {} ({}, checksum) VALUES ({}?)", t.name, t.fields, Placeholders(t.count)));
  q.BindRow(fields).Bind(t.count + 1, FieldsChecksum(fields)).Run();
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
  if (const auto o = evo::kOrigins.Parse(name)) return *o;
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

void CloseDatabase::operator()(sqlite3* db) const { sqlite3_close(db); }

Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

namespace {

using Database = std::unique_ptr<sqlite3, CloseDatabase>;

// opens `name` into `db`, which owns the connection even when opening fails (SQLite makes one
// then, for its message); SQLite's result code
int Connect(const std::string& name, int flags, Database& db) {
  sqlite3* handle = nullptr;
  const int rc = sqlite3_open_v2(name.c_str(), &handle, flags, nullptr);
  db.reset(handle);
  return rc;
}

}  // namespace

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
  const std::string tmp = s.path_ + kBuildingSuffix;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(tmp + suffix);
  {
    Database building;
    if (Connect(tmp, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, building) != SQLITE_OK) {
      throw InputError(fmt::format("{}: cannot create the database", tmp));
    }
    sqlite3* db = building.get();
    Exec(db, tmp, "BEGIN");
    Exec(db, tmp, kSchema);
    for (const auto& [key, value] :
         {std::pair<std::string, std::string>{"schema_version", std::to_string(kSchemaVersion)},
          {"written_by", VersionLine()}}) {
      InsertRow(db, tmp, kMetaTable, {key, value});
    }
    InsertRow(db, tmp, kExperimentTable,
              {std::int64_t{1}, experiment.name, experiment.source_path, experiment.given, experiment.resolved});
    for (const RunRecord& run : runs) {
      InsertRow(db, tmp, kRunsTable,
                {std::int64_t{run.run}, static_cast<std::int64_t>(run.seed), std::int64_t{run.generations},
                 std::int64_t{-1}, std::int64_t{0}, nullptr, nullptr});
    }
    Exec(db, tmp, "COMMIT");
  }
  fs::rename(tmp, s.path_);
  if (Connect(s.path_, SQLITE_OPEN_READWRITE, s.db_) != SQLITE_OK) {
    throw InputError(fmt::format("{}: cannot open the database", s.path_));
  }
  Exec(s.db_.get(), s.path_, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;");
  return s;
}

namespace {

// whether the file's own table has the column (a reader's view of the same name aside)
bool HasColumn(sqlite3* db, const std::string& path, const char* table, const char* column) {
  Statement q(db, path,
              fmt::format("SELECT COUNT(*) FROM pragma_table_info('{}', 'main') WHERE name = '{}'", table, column));
  return q.Step() && q.Int(0) > 0;
}

// How a reader opens the database: read-only, as a URI. A WAL database needs its -shm file, which
// SQLite creates beside it where the folder can be written. Where it cannot (read-only media, a
// folder of another user), a database whose write-ahead log is empty or gone holds everything in
// its file and is read as immutable; a log with content needs its -shm, and without one the
// file alone would be an older state, so that is refused.
std::string ReaderUri(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  bool immutable = false;
  if (::access(dir.empty() ? "." : dir.c_str(), W_OK) != 0) {
    std::error_code error;
    const std::uintmax_t wal = fs::file_size(path + "-wal", error);
    immutable = error || wal == 0;
    if (!immutable && !fs::exists(path + "-shm")) {
      throw InputError(fmt::format(
          "{}-wal: holds results not yet copied into {}, and its -shm file is missing in a folder that cannot be "
          "written; copy the folder to writable storage to read it",
          path, path));
    }
  }
  std::string uri = "file://";
  for (const char c : fs::absolute(path).string()) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) != 0 || std::strchr("/-._~", c) != nullptr) {
      uri += c;
    } else {
      uri += fmt::format("%{:02X}", u);
    }
  }
  return uri + (immutable ? "?mode=ro&immutable=1" : "?mode=ro");
}

// the schema version, its row verified where meta has checksums; the first read also tells a
// database from any other file. It is read before the schema is known, so it alone asks which
// columns there are.
int ReadSchemaVersion(sqlite3* db, const std::string& path) {
  bool checksums = false;
  std::vector<Field> row;
  std::optional<std::int64_t> checksum;
  try {
    checksums = HasColumn(db, path, "meta", "checksum");
    Statement q(db, path,
                fmt::format("SELECT key, value, {} FROM meta WHERE key = 'schema_version'",
                            checksums ? "checksum" : "NULL"));
    if (q.Step()) {
      row = ReadFields(q, 2);
      if (!q.Null(2)) checksum = q.Int(2);
    }
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: not a readable sigel database ({})", path,
                                 std::string(e.what()).substr(path.size() + 2)));
  }
  if (row.empty()) throw InputError(fmt::format("{}: not a sigel database (no schema version)", path));
  if (checksums && checksum != FieldsChecksum(row)) throw Damaged(path, "meta row schema_version");
  const std::string* text = std::get_if<std::string>(&row[1]);
  const int v = text != nullptr ? std::atoi(text->c_str()) : 0;
  if (v > kSchemaVersion) {
    throw InputError(fmt::format("{}: schema version {} is newer than this sigel reads ({}); use a newer sigel", path,
                                 v, kSchemaVersion));
  }
  if (v < 1) {
    throw InputError(fmt::format("{}: schema version {} is older than this sigel reads (1 to {})", path,
                                 text != nullptr ? *text : "?", kSchemaVersion));
  }
  if (v >= 2 && !checksums) {
    throw InputError(fmt::format(
        "{}: meta row schema_version is damaged (version {} without checksums); restore the database from a copy",
        path, v));
  }
  return v;
}

// SQLite's own check of every page; a writer runs it before writing anything
void QuickCheck(sqlite3* db, const std::string& path) {
  // it answers with rows: "ok", or one per problem found
  Statement check(db, path, "PRAGMA quick_check");
  const std::string verdict = check.Step() ? check.Text(0) : "no answer";
  if (verdict != "ok") {
    throw InputError(fmt::format("{}: the database is damaged ({}); restore it from a copy", path, verdict));
  }
}

// --- the schema's history ------------------------------------------------------
//
// Every query in this file is written once, for the newest schema. A writer brings an older
// database up to it at opening: the migrations after its version, in order, in one transaction
// that also sets the new version, so a writer killed midway leaves the old version intact. A
// reader must not write (it opens read-only, perhaps immutable, maybe on read-only media), so it
// reads an older database through views instead: temporary views (SQLite's temp schema, private
// to the connection, never the database file) named as the tables hide them, since an unqualified
// name is looked up in temp first, and present the file as a writer's migration would leave it.
// The views compute the checksums with the same SQL functions as the migration, so a reader reads
// an old database exactly as it reads it after a writer migrated it.

// the columns schema 1 gained during its life (cache_hits; individuals and checkpoints gained
// their checksums too, handled with the others), so that a database of schema 1 may lack them;
// `value` is what its rows from before read for them
struct GainedColumn {
  const char* table;
  const char* name;
  const char* definition;
  const char* value;
};
constexpr GainedColumn kGainedWithinVersion1[] = {{"generations", "cache_hits", "INTEGER NOT NULL DEFAULT 0", "0"}};

// schema 1 to 2: a checksum on every row. Those written before (every row of the decision
// tables; the programs and checkpoints of a sigel from before their checksums) get one computed
// from their fields as stored, so that from here on a row without one is damage.
void AddChecksums(sqlite3* db, const std::string& path) {
  for (const GainedColumn& c : kGainedWithinVersion1) {
    if (!HasColumn(db, path, c.table, c.name)) {
      Exec(db, path, fmt::format("ALTER TABLE {} ADD COLUMN {} {}", c.table, c.name, c.definition).c_str());
    }
  }
  for (const Table& t : kTables) {
    if (!HasColumn(db, path, t.name, "checksum")) {
      Exec(db, path, fmt::format("ALTER TABLE {} ADD COLUMN checksum INTEGER", t.name).c_str());
    }
    Exec(db, path,
         fmt::format("UPDATE {} SET checksum = {}({}) WHERE checksum IS NULL", t.name, t.checksum, t.fields).c_str());
  }
}

// A database of schema 1 as AddChecksums would make it, for a reader: per table a view with the
// columns gained within schema 1 filled in, and each row's checksum where it has one, else the one
// the migration would compute for it (a row of schema 1 without one thus reads unverified).
void ViewVersion1(sqlite3* db, const std::string& path) {
  for (const Table& t : kTables) {
    std::string filled;  // what the file lacks, appended to its own columns
    for (const GainedColumn& c : kGainedWithinVersion1) {
      if (t.name == std::string_view(c.table) && !HasColumn(db, path, c.table, c.name)) {
        filled += fmt::format(", {} AS {}", c.value, c.name);
      }
    }
    if (!HasColumn(db, path, t.name, "checksum")) filled += ", NULL AS checksum";
    // creating a temp view is no write to the file: Step, not Run (no fault injection either)
    Statement(db, path,
              fmt::format("CREATE TEMP VIEW {0} AS SELECT {1}, COALESCE(checksum, {2}({1})) AS checksum FROM "
                          "(SELECT *{3} FROM main.{0})",
                          t.name, t.fields, t.checksum, filled))
        .Step();
  }
}

// The steps, in order: `apply` brings a writer's database of version `to` - 1 to `to`; `view`
// presents a database of version `to` - 1 to a reader as the newest schema. Views read the file's
// own tables, so they do not stack as the steps do: a new version brings every older version's
// `view` up to it (the second assert is the reminder).
struct Migration {
  int to;
  void (*apply)(sqlite3* db, const std::string& path);
  void (*view)(sqlite3* db, const std::string& path);
};
constexpr Migration kMigrations[] = {{2, AddChecksums, ViewVersion1}};
static_assert(static_cast<int>(std::size(kMigrations)) == kSchemaVersion - 1,
              "a migration for every schema version after 1");
static_assert(kSchemaVersion == 2, "ViewVersion1 presents schema 1 as schema 2: update it for the new version");

// a writer's: every migration after `version`, in one transaction
void Migrate(sqlite3* db, const std::string& path, int version) {
  if (version == kSchemaVersion) return;
  Exec(db, path, "BEGIN IMMEDIATE");
  try {
    for (const Migration& m : kMigrations) {
      if (m.to > version) m.apply(db, path);
    }
    const std::vector<Field> row = {std::string("schema_version"), std::to_string(kSchemaVersion)};
    Statement q(db, path, "UPDATE meta SET value = ?, checksum = ? WHERE key = 'schema_version'");
    q.Bind(1, row[1]).Bind(2, FieldsChecksum(row)).Run();
    Exec(db, path, "COMMIT");
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

}  // namespace

Store Store::Open(const std::string& dir, bool write) {
  Store s;
  s.path_ = DbPath(dir);
  if (!fs::is_regular_file(s.path_) && fs::exists(s.path_ + kBuildingSuffix)) {
    throw InputError(
        fmt::format("{}: holds no finished database: sigel run was stopped while creating it, before anything was "
                    "computed; start it again with sigel run EXPERIMENT --out {}",
                    dir, dir));
  }
  if (!fs::is_regular_file(s.path_)) {
    throw InputError(fmt::format("{}: no sigel database here (not an output folder of sigel run)", dir));
  }
  if (write) s.lock_ = std::make_unique<Lock>(dir);
  const int rc = write ? Connect(s.path_, SQLITE_OPEN_READWRITE, s.db_)
                       : Connect(ReaderUri(s.path_), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, s.db_);
  sqlite3* db = s.db_.get();
  if (rc != SQLITE_OK) {
    throw InputError(fmt::format("{}: cannot open the database: {}", s.path_, sqlite3_errmsg(db)));
  }
  sqlite3_busy_timeout(db, 5000);
  RegisterChecksums(db, s.path_);
  const int version = ReadSchemaVersion(db, s.path_);
  QuickCheck(db, s.path_);  // before anything is written
  if (write) {
    if (sqlite3_db_readonly(db, "main") == 1) {
      throw InputError(
          fmt::format("{}: cannot write: the database file is read-only; a writer needs a writable database", s.path_));
    }
    Exec(db, s.path_, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;");
    Migrate(db, s.path_, version);
  } else if (version < kSchemaVersion) {
    kMigrations[version - 1].view(db, s.path_);
  }
  // every meta row, so that a damaged key is found too (a lookup by key would just miss it)
  Statement meta(db, s.path_, "SELECT key, value, checksum FROM meta");
  while (meta.Step()) VerifyRow(meta, kMetaTable.count, s.path_, [&] { return "meta row " + meta.Text(0); });
  return s;
}

ExperimentRecord Store::Experiment() const {
  Statement q(db_.get(), path_,
              fmt::format("SELECT {}, checksum FROM experiment WHERE id = 1", kExperimentTable.fields));
  if (!q.Step()) throw InputError(fmt::format("{}: the database holds no experiment", path_));
  VerifyRow(q, kExperimentTable.count, path_, [] { return std::string("experiment row"); });
  return {q.Text(1), q.Text(2), q.Text(3), q.Text(4)};
}

std::optional<std::string> Store::Meta(const std::string& key) const {
  Statement q(db_.get(), path_, "SELECT key, value, checksum FROM meta WHERE key = ?");
  q.Bind(1, key);
  if (!q.Step()) return std::nullopt;
  VerifyRow(q, kMetaTable.count, path_, [&] { return "meta row " + key; });
  return q.Text(1);
}

void Store::SetMeta(const std::string& key, const std::string& value) {
  const std::int64_t checksum = FieldsChecksum({key, value});
  Statement q(db_.get(), path_,
              "INSERT INTO meta (key, value, checksum) VALUES (?, ?, ?) ON CONFLICT (key) DO UPDATE SET value = ?, "
              "checksum = ?");
  q.Bind(1, key).Bind(2, value).Bind(3, checksum).Bind(4, value).Bind(5, checksum).Run();
}

namespace {

RunRecord RunFromRow(const Statement& q) {
  RunRecord r;
  r.run = static_cast<int>(q.Int(0));
  r.seed = static_cast<std::uint64_t>(q.Int(1));
  r.generations = static_cast<int>(q.Int(2));
  r.generation = static_cast<int>(q.Int(3));
  r.finished = q.Int(4) != 0;
  r.best_fitness = q.Real(5);
  r.digest = q.Text(6);
  return r;
}

evo::GenerationStats StatsFromRow(const Statement& q) {
  evo::GenerationStats s;
  s.generation = static_cast<int>(q.Int(1));
  s.best = q.Real(2);
  s.mean = q.Real(3);
  s.worst = q.Real(4);
  s.evaluations = q.Int(5);
  s.simulated_steps = q.Int(6);
  s.wall_seconds = q.Real(7);
  s.busy_seconds = q.Real(8);
  s.cache_hits = q.Int(9);
  return s;
}

std::string RunRow(const Statement& q) { return fmt::format("runs row {}", q.Int(0)); }
std::string GenerationRow(const Statement& q) {
  return fmt::format("generations row of run {}, generation {}", q.Int(0), q.Int(1));
}

// every generation row (`where` narrows it) with its checksum, in run and generation order
std::string GenerationsQuery(const char* where) {
  return fmt::format("SELECT {}, checksum FROM generations {} ORDER BY run, generation", kGenerationsTable.fields,
                     where);
}

}  // namespace

std::vector<RunRecord> Store::Runs() const {
  std::vector<RunRecord> runs;
  {
    Statement q(db_.get(), path_, fmt::format("SELECT {}, checksum FROM runs ORDER BY run", kRunsTable.fields));
    while (q.Step()) {
      VerifyRow(q, kRunsTable.count, path_, [&] { return RunRow(q); });
      runs.push_back(RunFromRow(q));
    }
  }
  // evaluations and cache hits summed over the runs' verified generation rows
  Statement g(db_.get(), path_, GenerationsQuery(""));
  std::size_t i = 0;
  while (g.Step()) {
    VerifyRow(g, kGenerationsTable.count, path_, [&] { return GenerationRow(g); });
    const int run = static_cast<int>(g.Int(0));
    while (i < runs.size() && runs[i].run < run) ++i;  // both in run order
    if (i == runs.size() || runs[i].run != run) continue;
    runs[i].evaluations += g.Int(5);
    runs[i].cache_hits += g.Int(9);
  }
  return runs;
}

std::vector<evo::GenerationStats> Store::Stats(int run) const {
  std::vector<evo::GenerationStats> out;
  Statement q(db_.get(), path_, GenerationsQuery("WHERE run = ?"));
  q.Bind(1, run);
  while (q.Step()) {
    VerifyRow(q, kGenerationsTable.count, path_, [&] { return GenerationRow(q); });
    out.push_back(StatsFromRow(q));
  }
  return out;
}

namespace {

// the columns ReadIndividual reads
std::string IndividualColumns(bool program = true) {
  return fmt::format("generation, origin, parent1, parent2, fitness, evaluated, {}, checksum",
                     // an empty program's bytes in place of the blob
                     program ? "program" : "x'5347500100000000'");
}

// individual `id` of `run` from a row of IndividualColumns (starting at column `c`), its
// checksum verified when the program was read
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
  if (program &&
      (q.Null(c + 7) ||
       q.Int(c + 7) !=
           IndividualChecksum(run, id, x.generation, origin, x.parent1, x.parent2, x.fitness, x.evaluated, bytes))) {
    throw InputError(fmt::format(
        "{}: damaged row: run {}, generation {}, individual {} does not match its checksum; restore the database "
        "from a copy",
        path, run, x.generation, id));
  }
  x.program = vm::DecodeProgramBytes(bytes, fmt::format("{}: individual {}", path, id));
  return x;
}

// the individuals a checkpoint's slot list names, in slot order
evo::Population ReadSlots(sqlite3* db, const std::string& path, int run, int generation,
                          const std::vector<std::uint8_t>& slots) {
  if (slots.size() % 8 != 0) {
    throw InputError(fmt::format("{}: corrupt checkpoint of run {} generation {}", path, run, generation));
  }
  evo::Population population;
  const std::string sql =
      fmt::format("SELECT {} FROM individuals WHERE run = ? AND id = ?", IndividualColumns());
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
      fmt::format("SELECT id, {} FROM individuals WHERE run = ? ORDER BY id", IndividualColumns());
  Statement q(db_.get(), path_, sql.c_str());
  q.Bind(1, run);
  while (q.Step()) {
    out.push_back(ReadIndividual(q, 1, run, static_cast<std::uint64_t>(q.Int(0)), path_));
  }
  return out;
}

std::optional<evo::Individual> Store::FindIndividual(int run, std::uint64_t id, bool program) const {
  const std::string sql =
      fmt::format("SELECT {} FROM individuals WHERE run = ? AND id = ?", IndividualColumns(program));
  Statement q(db_.get(), path_, sql.c_str());
  q.Bind(1, run).Bind(2, static_cast<std::int64_t>(id));
  if (!q.Step()) return std::nullopt;
  return ReadIndividual(q, 0, run, id, path_, program);
}

std::optional<evo::EvolutionState> Store::LatestCheckpoint(int run) const {
  Statement q(db_.get(), path_,
              "SELECT generation, master, next_id, slots, checksum FROM checkpoints WHERE run = ? ORDER BY generation "
              "DESC LIMIT 1");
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
  if (q.Null(4) || q.Int(4) != CheckpointChecksum(run, state.generation, master, state.next_id, slots)) {
    throw InputError(
        fmt::format("{}: damaged row: the checkpoint of run {}, generation {} does not match its checksum; restore the "
                    "database from a copy",
                    path_, run, state.generation));
  }
  state.population = ReadSlots(db_.get(), path_, run, state.generation, slots);
  return state;
}

evo::Population Store::PopulationAt(int run, int generation) const {
  if (generation < 0) {
    std::optional<evo::EvolutionState> state = LatestCheckpoint(run);
    if (!state) throw InputError(fmt::format("{}: run {} has no stored generation yet", path_, run));
    return state->population;
  }
  Statement c(db_.get(), path_,
              "SELECT slots, master, next_id, checksum FROM checkpoints WHERE run = ? AND generation = ?");
  c.Bind(1, run).Bind(2, generation);
  if (!c.Step()) throw InputError(fmt::format("{}: run {} has no generation {}", path_, run, generation));
  const std::vector<std::uint8_t> slots = c.Blob(0);
  if (c.Null(3) ||
      c.Int(3) != CheckpointChecksum(run, generation, c.Blob(1), static_cast<std::uint64_t>(c.Int(2)), slots)) {
    throw InputError(
        fmt::format("{}: damaged row: the checkpoint of run {}, generation {} does not match its checksum; restore the "
                    "database from a copy",
                    path_, run, generation));
  }
  return ReadSlots(db_.get(), path_, run, generation, slots);
}

// the run's row after a generation, read (and verified) first for the fields that stay
void Store::UpdateRun(int run, int generation, bool finished, double best_fitness, const std::string& digest) {
  std::vector<Field> fields;
  {
    Statement q(db_.get(), path_, fmt::format("SELECT {}, checksum FROM runs WHERE run = ?", kRunsTable.fields));
    q.Bind(1, run);
    if (!q.Step()) throw InputError(fmt::format("{}: holds no run {}", path_, run));
    VerifyRow(q, kRunsTable.count, path_, [&] { return RunRow(q); });
    fields = ReadFields(q, kRunsTable.count);
  }
  fields[3] = std::int64_t{generation};
  fields[4] = std::int64_t{finished ? 1 : 0};
  fields[5] = best_fitness;
  fields[6] = digest;
  Statement u(db_.get(), path_,
              "UPDATE runs SET generation = ?, finished = ?, best_fitness = ?, digest = ?, checksum = ? WHERE run = ?");
  u.Bind(1, fields[3]).Bind(2, fields[4]).Bind(3, fields[5]).Bind(4, fields[6]).Bind(5, FieldsChecksum(fields));
  u.Bind(6, run).Run();
}

void Store::SaveGeneration(int run, const evo::GenerationStats& s, const std::vector<evo::Individual>& created,
                           const evo::EvolutionState& state, const evo::Individual& best, const std::string& digest,
                           bool finished) {
  Exec(db_.get(), path_, "BEGIN IMMEDIATE");
  try {
    InsertRow(db_.get(), path_, kGenerationsTable,
              {std::int64_t{run}, std::int64_t{s.generation}, s.best, s.mean, s.worst, s.evaluations,
               s.simulated_steps, s.wall_seconds, s.busy_seconds, s.cache_hits});
    Statement ind(
        db_.get(), path_,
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
        db_.get(), path_,
        "INSERT INTO checkpoints (run, generation, master, next_id, slots, checksum) VALUES (?, ?, ?, ?, ?, ?)");
    c.Bind(1, run).Bind(2, state.generation).BindBlob(3, master.data(), master.size());
    c.Bind(4, static_cast<std::int64_t>(state.next_id)).BindBlob(5, slots.data(), slots.size());
    c.Bind(6, CheckpointChecksum(run, state.generation, master, state.next_id, slots)).Run();
    UpdateRun(run, state.generation, finished, best.fitness, digest);
    Exec(db_.get(), path_, "COMMIT");
  } catch (...) {
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  // into the database file itself now and then, so that a lost -wal file loses little; passive:
  // a reader (the dashboard) is never waited for, what it still reads waits for the next time
  if (++saved_ % kCheckpointEvery == 0) {
    sqlite3_wal_checkpoint_v2(db_.get(), nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
  }
}

}  // namespace sigel::store
