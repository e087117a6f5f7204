// One output folder a dashboard serves: read through one read-only store connection kept open
// (one caller at a time) while the folder's database is the same file, its robot loaded once for
// replays, and, when this server created it,
// the thread of the run it started. Its status combines the runs of this server, the folder's
// lock (a sigel run of another process) and the stored runs.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "sigel/common/enum_table.h"
#include "sigel/experiment/output_folder.h"
#include "sigel/experiment/stop_token.h"

namespace sigel::sim {
class Robot;
}

namespace sigel::server {

// of an experiment or one of its runs: X(enumerator, name as the API sends it), in value order
#define SIGEL_STATUSES(X) \
  X(kNew, "new")          \
  X(kRunning, "running")  \
  X(kStopped, "stopped")  \
  X(kFinished, "finished")

enum class Status { SIGEL_STATUSES(SIGEL_ENUMERATOR) };
inline constexpr auto kStatuses = SIGEL_ENUM_TABLE(Status, SIGEL_STATUSES);

constexpr std::string_view StatusName(Status status) { return kStatuses.Name(status); }

// the file that marks an output folder as created by a dashboard (and so writable by one)
inline constexpr const char* kCreatedMarker = "dashboard-created";

// is DIR's store lock held by another process (a sigel run or resume elsewhere)?
bool LockedElsewhere(const std::string& dir);

class ServedExperiment {
 public:
  ServedExperiment(std::string id, std::string dir, bool writable);
  ~ServedExperiment();
  ServedExperiment(const ServedExperiment&) = delete;
  ServedExperiment& operator=(const ServedExperiment&) = delete;

  const std::string& id() const { return id_; }
  const std::string& dir() const { return dir_; }
  bool writable() const { return writable_; }
  bool running_here() const { return running_.load(); }
  // the message of the last run of this server that failed, or empty
  std::string last_error() const;

  // calls f(folder) with the folder opened read-only, one caller at a time; the connection is
  // kept while the database is the same file: one replaced (sigel run --force) is opened afresh,
  // one removed is a 404
  template <class F>
  auto Read(F&& f) const {
    const std::lock_guard lock(mutex_);
    return f(Folder());
  }
  // the experiment's robot, loaded once (for replays)
  std::shared_ptr<const sim::Robot> Robot() const;

  // the status as of now: runs of this server, the folder's lock, the stored runs
  Status CurrentStatus() const;
  // has the folder's database gone (removed, or not a regular file any more)?
  bool Gone() const;

 private:
  friend class Catalog;
  friend class LiveObserver;
  const experiment::OutputFolder& Folder() const;
  // which file a path names: device, inode and birth time (an inode number is soon reused)
  struct FileIdentity {
    std::uint64_t device = 0;
    std::uint64_t inode = 0;
    std::int64_t born_ns = 0;
    bool operator==(const FileIdentity&) const = default;
  };
  static std::optional<FileIdentity> IdentityOf(const std::string& path);

  std::string id_;
  std::string dir_;
  bool writable_;
  mutable std::mutex mutex_;
  mutable std::optional<experiment::OutputFolder> reader_;
  mutable FileIdentity reader_file_;  // the database reader_ has open
  mutable std::mutex robot_mutex_;
  mutable std::shared_ptr<const sim::Robot> robot_;
  // a run of this server; run_mutex_ orders starting, stopping and joining it
  std::mutex run_mutex_;
  std::thread thread_;
  experiment::StopSource stop_;
  std::atomic<bool> running_{false};
  // what the poller and the observer last published
  mutable std::mutex seen_mutex_;
  mutable std::map<int, int> seen_generation_;
  mutable std::optional<Status> seen_status_;  // both forgotten when the database is replaced
  std::string last_error_;
};

}  // namespace sigel::server
