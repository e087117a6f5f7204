// The store: one SQLite database per output folder (DIR/sigel.db, WAL mode). It holds the
// experiment as given and as resolved, the runs, per-generation statistics, every individual
// ever made with its parents, and a checkpoint per generation (slots + master stream state).
// Each generation is one transaction, so a killed process loses at most the generation it was
// in; every row carries a checksum that reading verifies, so damage is an error naming the row. A
// writer locks the folder and DIR/sigel.lock, so two processes never write one database, and
// upgrades an older schema at opening; a reader opens read-only, so read-only media read.
// Schema: docs/store.md.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sigel/evo/evolution_state.h"
#include "sigel/evo/individual.h"

// the database connection, kept opaque so that callers need not see <sqlite3.h>
struct sqlite3;

namespace sigel::store {

// closes a connection (the deleter a Store owns its connection with)
struct CloseDatabase {
  void operator()(sqlite3* db) const;
};

// 2: checksums on the meta, experiment, runs and generations rows (a writer migrates version 1;
// the history is kMigrations in store.cc)
inline constexpr int kSchemaVersion = 2;
// the write-ahead log is copied into the database file after every this many saved generations
inline constexpr int kCheckpointEvery = 5;

struct RunRecord {
  int run = 0;
  std::uint64_t seed = 0;
  int generations = 0;  // planned
  int generation = -1;  // last stored; -1 = none yet
  bool finished = false;
  double best_fitness = 0.0;
  std::string digest;
  std::int64_t evaluations = 0;  // over its stored generations
  std::int64_t cache_hits = 0;
};

struct ExperimentRecord {
  std::string name;
  std::string source_path;  // the file it was read from
  std::string given;        // its text
  std::string resolved;     // every parameter after defaults and overrides (TOML)
};

class Store {
 public:
  // a new database in `dir` (created if needed); refuses a folder that already holds one unless
  // `replace`; takes the lock
  static Store Create(const std::string& dir, const ExperimentRecord& experiment, const std::vector<RunRecord>& runs,
                      bool replace);
  // an existing database; `write` takes the lock, runs SQLite's quick check and migrates an older
  // schema before anything else is written. A reader opens read-only (immutable where the folder
  // cannot be written) and reads an older schema as if migrated, writing nothing. Throws
  // InputError for a missing, corrupt, truncated, damaged or foreign file, or a schema version
  // this sigel does not read.
  static Store Open(const std::string& dir, bool write);

  // = default in store.cc, where Lock is complete
  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  // --- reading --------------------------------------------------------------
  ExperimentRecord Experiment() const;
  std::vector<RunRecord> Runs() const;
  std::vector<evo::GenerationStats> Stats(int run) const;
  std::optional<evo::EvolutionState> LatestCheckpoint(int run) const;
  // the population after `generation` (-1: the latest)
  evo::Population PopulationAt(int run, int generation) const;
  // every individual the run made, in the order of their ids
  std::vector<evo::Individual> Individuals(int run) const;
  // one individual of the run by id, or nothing; without `program` its program is left empty
  std::optional<evo::Individual> FindIndividual(int run, std::uint64_t id, bool program = true) const;
  const std::string& path() const { return path_; }
  // a value of the meta table (what sigel notes about the folder), if set
  std::optional<std::string> Meta(const std::string& key) const;

  // --- writing (one transaction) ----------------------------------------------
  void SetMeta(const std::string& key, const std::string& value);
  void SaveGeneration(int run, const evo::GenerationStats& stats, const std::vector<evo::Individual>& created,
                      const evo::EvolutionState& state, const evo::Individual& best, const std::string& digest,
                      bool finished);

 private:
  Store() = default;
  struct Lock;
  void UpdateRun(int run, int generation, bool finished, double best_fitness, const std::string& digest);

  // the lock first: members are destroyed last to first, so the connection is closed (and its
  // log copied into the file) before another writer may come in
  std::unique_ptr<Lock> lock_;
  std::unique_ptr<sqlite3, CloseDatabase> db_;
  std::string path_;
  int saved_ = 0;  // generations saved through this connection
};

}  // namespace sigel::store
