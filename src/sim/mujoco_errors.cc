#include "sigel/sim/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <csetjmp>
#include <cstring>
#include <mutex>
#include <string>

namespace sigel::sim {

namespace {

thread_local std::string last_warning;
// where a guarded call on this thread returns to, and its error's text (no allocation on the
// error path: the evaluation loop allocates nothing)
thread_local std::jmp_buf* guard = nullptr;
thread_local char last_error[1024];

void OnError(const char* message) {
  if (guard != nullptr) {
    std::strncpy(last_error, message, sizeof last_error - 1);
    last_error[sizeof last_error - 1] = '\0';
    std::longjmp(*guard, 1);
  }
  throw MujocoError(std::string("MuJoCo: ") + message);
}

void OnWarning(const char* message) { last_warning = message; }

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnError;
    mju_user_warning = OnWarning;
  });
}

bool GuardMujoco(void (*fn)(void*), void* context) noexcept {
  std::jmp_buf here;
  std::jmp_buf* const outer = guard;  // guards nest: a guarded call may guard again
  if (setjmp(here) != 0) {
    guard = outer;
    return false;
  }
  guard = &here;
  fn(context);
  guard = outer;
  return true;
}

std::string LastMujocoError() { return std::string("MuJoCo: ") + last_error; }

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
