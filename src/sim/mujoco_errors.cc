#include "sigel/sim/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <mutex>
#include <string>

namespace sigel::sim {

namespace {

thread_local std::string last_warning;

void OnError(const char* message) { throw MujocoError(std::string("MuJoCo: ") + message); }

void OnWarning(const char* message) { last_warning = message; }

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnError;
    mju_user_warning = OnWarning;
  });
}

std::string TakeMujocoWarning() {
  std::string w;
  w.swap(last_warning);
  return w;
}

bool AnyMujocoWarning(const mjData& d) {
  for (const mjWarningStat& w : d.warning) {
    if (w.number > 0) return true;
  }
  return false;
}

}  // namespace sigel::sim
