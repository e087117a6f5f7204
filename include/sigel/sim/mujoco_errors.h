// MuJoCo must never end the process: its error and warning callbacks are routed here. An error
// inside a guarded call (GuardMujoco) returns to the guard by longjmp, as MuJoCo's own bindings
// do, so no C++ exception ever unwinds through MuJoCo's C frames; the caller then resets its
// mjData (an error leaves MuJoCo's stack in it unbalanced). Unguarded, the handler throws
// MujocoError: only for MuJoCo's model compiler, which is C++ and catches its own errors.
#pragma once

#include <stdexcept>
#include <string>

#include "sigel/sim/mujoco_types.h"

namespace sigel::sim {

// thrown by the error handler outside a guarded call
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// installs mju_user_error and mju_user_warning (records the text for the calling thread);
// idempotent and thread-safe
void InstallMujocoHandlers();

// runs fn(context); false if MuJoCo raised an error inside (its message: LastMujocoError()).
// Nothing between here and MuJoCo is unwound: fn must own no objects with destructors.
bool GuardMujoco(void (*fn)(void*), void* context) noexcept;

// the same for a callable (its body under the same rule)
template <class F>
bool GuardMujoco(F& f) noexcept {
  return GuardMujoco([](void* p) { (*static_cast<F*>(p))(); }, &f);
}

// "MuJoCo: " and the message of the last error a guarded call on this thread returned
std::string LastMujocoError();

// the last MuJoCo warning issued on this thread since the last call, then cleared
std::string TakeMujocoWarning();

// MuJoCo counted a warning in `d` (e.g. it reset a diverging state)
bool AnyMujocoWarning(const mjData& d);

}  // namespace sigel::sim
