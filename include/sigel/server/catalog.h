// The experiments a dashboard serves: every output folder named on the command line or found
// inside a named folder or the --experiments folder, each read through one read-only store
// connection kept open. It starts and stops the runs of the experiments it created (on a thread
// of their own, through the experiment engine), and a poller call publishes progress and status
// changes of every folder, including runs of other processes, to the event hub.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "sigel/experiment/output_folder.h"
#include "sigel/experiment/stop_token.h"
#include "sigel/server/event_hub.h"
#include "sigel/server/served_experiment.h"
#include "sigel/vm/program.h"

namespace sigel::server {

// an experiment's name (its folder and id) is at most this long: [A-Za-z0-9._-]{1,128}
inline constexpr std::size_t kMaxNameLength = 128;

struct CatalogOptions {
  std::vector<std::string> dirs;  // output folders, or folders holding output folders
  std::string experiments;        // where new experiments are created; empty = no creating
};

class Catalog {
 public:
  Catalog(CatalogOptions options, EventHub& hub);
  ~Catalog();  // stops every run at its generation boundary and waits for it
  Catalog(const Catalog&) = delete;
  Catalog& operator=(const Catalog&) = delete;

  // looks for output folders that appeared since the last scan
  void Scan();
  std::vector<std::shared_ptr<ServedExperiment>> All() const;
  std::shared_ptr<ServedExperiment> Find(std::string_view id) const;  // null if unknown

  // one round of the poller (about once a second): rescans, publishes new generations of runs
  // of other processes as "progress" and every status change as "status"
  void Poll();

  // --- steering (throws ApiError) ---------------------------------------------------
  // a new output folder under the experiments folder; `seeds` become generation 0's imports
  std::string Create(const std::string& name, const std::string& toml, const std::vector<vm::Program>& seeds);
  // runs or resumes every unfinished run of a writable experiment in the background
  void Start(const std::string& id, int threads);
  void Stop(const std::string& id);
  // every run of this server asked to stop, and waited for
  void StopAll();

  // is `path` inside one of the served folders?
  bool Serves(const std::string& path) const;
  // throws ApiError 403 when an experiment given to the server would make it read a file outside
  // its folders (a robot model path, an [init] import); built-in robot names are fine
  void CheckReads(const config::Experiment& e) const;
  const std::string& experiments_folder() const { return options_.experiments; }

 private:
  void Add(const std::string& dir, bool writable);
  void Refresh(ServedExperiment& x, bool progress);
  void PublishStatus(ServedExperiment& x, Status status);

  CatalogOptions options_;
  EventHub& hub_;
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<ServedExperiment>> experiments_;
  std::mutex create_mutex_;
  std::atomic<bool> closing_{false};  // after StopAll: nothing starts any more
};

}  // namespace sigel::server
