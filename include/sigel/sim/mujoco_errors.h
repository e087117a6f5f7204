// MuJoCo must never end the process: its error and warning callbacks are routed here.
#pragma once

#include <stdexcept>
#include <string>

#include "sigel/sim/mujoco_types.h"

namespace sigel::sim {

// thrown (through MuJoCo's C frames) by the error handler
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// installs mju_user_error (throws MujocoError) and mju_user_warning (records the text for the
// calling thread); idempotent and thread-safe
void InstallMujocoHandlers();

// the last MuJoCo warning issued on this thread since the last call, then cleared
std::string TakeMujocoWarning();

// MuJoCo counted a warning in `d` (e.g. it reset a diverging state)
bool AnyMujocoWarning(const mjData& d);

}  // namespace sigel::sim
