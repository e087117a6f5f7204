#include "sigel/server/served_experiment.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sigel/config/experiment.h"
#include "sigel/server/api_error.h"
#include "sigel/sim/robot.h"

namespace sigel::server {

namespace fs = std::filesystem;

bool LockedElsewhere(const std::string& dir) {
  const std::string file = (fs::path(dir) / "sigel.lock").string();
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return false;
  // /proc/locks names every flock by device and inode, so nobody's lock is disturbed by asking
  std::ifstream locks("/proc/locks");
  if (locks) {
    const std::string wanted = fmt::format("{:02x}:{:02x}:{}", major(st.st_dev), minor(st.st_dev), st.st_ino);
    std::string line;
    while (std::getline(locks, line)) {
      if (line.find("->") != std::string::npos || line.find("FLOCK") == std::string::npos) continue;
      std::istringstream fields(line);
      std::string field;
      std::vector<std::string> all;
      while (fields >> field) all.push_back(field);
      if (all.size() >= 6 && all[5] == wanted) {
        // our own process's lock is a run of this server, reported as such by the caller
        return all[4] != std::to_string(::getpid());
      }
    }
    return false;
  }
  // without /proc: try the lock for an instant
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  if (!held) ::flock(fd, LOCK_UN);
  ::close(fd);
  return held;
}

// --- one served experiment ---------------------------------------------------------

ServedExperiment::ServedExperiment(std::string id, std::string dir, bool writable)
    : id_(std::move(id)), dir_(std::move(dir)), writable_(writable) {}

ServedExperiment::~ServedExperiment() {
  stop_.RequestStop();
  const std::lock_guard run_lock(run_mutex_);
  if (thread_.joinable()) thread_.join();
}

std::string ServedExperiment::last_error() const {
  const std::lock_guard lock(seen_mutex_);
  return last_error_;
}

std::optional<ServedExperiment::FileIdentity> ServedExperiment::IdentityOf(const std::string& path) {
  struct statx sx {};
  if (::statx(AT_FDCWD, path.c_str(), 0, STATX_TYPE | STATX_INO | STATX_BTIME, &sx) != 0) return std::nullopt;
  if (!S_ISREG(sx.stx_mode)) return std::nullopt;
  FileIdentity id;
  id.device = (static_cast<std::uint64_t>(sx.stx_dev_major) << 32) | sx.stx_dev_minor;
  id.inode = sx.stx_ino;
  if ((sx.stx_mask & STATX_BTIME) != 0) {
    id.born_ns = static_cast<std::int64_t>(sx.stx_btime.tv_sec) * 1000000000 + sx.stx_btime.tv_nsec;
  }
  return id;
}

bool ServedExperiment::Gone() const { return !IdentityOf((fs::path(dir_) / "sigel.db").string()); }

const experiment::OutputFolder& ServedExperiment::Folder() const {
  const std::optional<FileIdentity> now = IdentityOf((fs::path(dir_) / "sigel.db").string());
  if (!now) {
    reader_.reset();
    throw ApiError(404, fmt::format("experiment \"{}\": its folder {} holds no database any more", id_, dir_));
  }
  if (reader_ && reader_file_ != *now) {
    // replaced: what was read from the old file (its robot, the generations seen) goes with it
    reader_.reset();
    {
      const std::lock_guard lock(robot_mutex_);
      robot_.reset();
    }
    const std::lock_guard lock(seen_mutex_);
    seen_generation_.clear();
    seen_status_.reset();
  }
  if (!reader_) {
    reader_.emplace(experiment::OutputFolder::Open(dir_, false));
    reader_file_ = *now;
  }
  return *reader_;
}

std::shared_ptr<const sim::Robot> ServedExperiment::Robot() const {
  const config::Experiment e = Read([](const experiment::OutputFolder& f) { return f.experiment(); });
  const std::lock_guard lock(robot_mutex_);
  if (!robot_) robot_ = std::make_shared<const sim::Robot>(sim::Robot::Load(e.robot));
  return robot_;
}

Status ServedExperiment::CurrentStatus() const {
  if (running_here() || LockedElsewhere(dir_)) return Status::kRunning;
  const std::vector<store::RunRecord> runs = Read([](const experiment::OutputFolder& f) { return f.Runs(); });
  const bool any = std::any_of(runs.begin(), runs.end(), [](const store::RunRecord& r) { return r.generation >= 0; });
  const bool all = std::all_of(runs.begin(), runs.end(), [](const store::RunRecord& r) { return r.finished; });
  if (all) return Status::kFinished;
  return any ? Status::kStopped : Status::kNew;
}

}  // namespace sigel::server
