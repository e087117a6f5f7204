#include "src/server/robot_checks.h"

#include <cstddef>
#include <exception>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "sigel/config/experiment_keys.h"
#include "sigel/server/api.h"
#include "sigel/server/api_error.h"
#include "sigel/sim/robot.h"

namespace sigel::server {

namespace {

// "NAME (A actuators, S sensor channels); start: ..." of experiments' robots, loaded as sigel
// check loads them, on threads of their own (a load cannot be interrupted), at most
// kModelChecksAtOnce at once; a check of a model being loaded waits for that load. Remembered
// for the same robot settings and model file, since a form checks often. Never destroyed: a load
// left running may outlive the statics at exit.
class RobotSummaries {
 public:
  static RobotSummaries& Shared() {
    static RobotSummaries& shared = *new RobotSummaries;
    return shared;
  }

  // the summary, when it comes; a 503 when kModelChecksAtOnce loads are running already
  std::shared_future<experiment::RobotCheck> Summary(const config::Experiment& e) {
    const std::string key = KeyOf(e);
    const std::lock_guard lock(mutex_);
    if (auto it = known_.find(key); it != known_.end()) {
      std::promise<experiment::RobotCheck> ready;
      ready.set_value(it->second);
      return ready.get_future().share();
    }
    if (auto it = loading_.find(key); it != loading_.end()) return it->second;
    if (loading_.size() >= static_cast<std::size_t>(kModelChecksAtOnce)) {
      throw ApiError(503, fmt::format("{} model checks are running already: try again later", kModelChecksAtOnce),
                     "robot.model");
    }
    auto result = std::make_shared<std::promise<experiment::RobotCheck>>();
    std::shared_future<experiment::RobotCheck> summary = result->get_future().share();
    try {
      std::thread([this, e, key, result] { Load(e, key, *result); }).detach();
    } catch (const std::system_error&) {
      throw ApiError(503, "no thread for a model check: try again later", "robot.model");
    }
    loading_[key] = summary;
    return summary;
  }

 private:
  static std::string KeyOf(const config::Experiment& e) {
    std::string key = fmt::format("{}", e.robot.timestep);
    for (const auto& [k, v] : config::ExperimentParameters(e)) {
      if (k.rfind("robot.", 0) == 0) key += fmt::format("|{}={}", k, v);
    }
    std::error_code ec;
    const auto changed = std::filesystem::last_write_time(sim::ResolveRobotPath(e.robot.model), ec);
    if (!ec) key += fmt::format("|{}", changed.time_since_epoch().count());
    return key;
  }

  void Load(const config::Experiment& e, const std::string& key, std::promise<experiment::RobotCheck>& result) {
    experiment::RobotCheck summary;
    std::exception_ptr error;
    try {
      summary = experiment::CheckRobot(e);
    } catch (...) {
      error = std::current_exception();
    }
    {
      const std::lock_guard lock(mutex_);
      loading_.erase(key);
      if (!error) {
        if (known_.size() >= 64) known_.clear();
        known_[key] = summary;
      }
    }
    if (error) {
      result.set_exception(error);
    } else {
      result.set_value(std::move(summary));
    }
  }

  std::mutex mutex_;
  std::map<std::string, experiment::RobotCheck> known_;
  std::map<std::string, std::shared_future<experiment::RobotCheck>> loading_;
};

// the robot's summary within `limit`: past it the request is answered (503) and the load goes on
}  // namespace

experiment::RobotCheck BoundedRobotCheck(const config::Experiment& e, std::chrono::milliseconds limit) {
  const std::shared_future<experiment::RobotCheck> summary = RobotSummaries::Shared().Summary(e);
  if (summary.wait_for(limit) != std::future_status::ready) {
    throw ApiError(503,
                   fmt::format("robot.model: checking {} took longer than {:g} s, the limit of a check here; `sigel "
                               "check` on the command line has none",
                               e.robot.model, std::chrono::duration<double>(limit).count()),
                   "robot.model");
  }
  return summary.get();
}

}  // namespace sigel::server
