// The robot checks of the dashboard's /api/check (private to server): loaded as sigel check
// loads them, but bounded in time and in how many run at once, and remembered.
#pragma once

#include <chrono>

#include "sigel/config/experiment.h"
#include "sigel/experiment/experiment_check.h"

namespace sigel::server {

// the robot's check within `limit`: past it, or past kModelChecksAtOnce loads running, a 503
// ApiError (the load goes on, and a later check of the same robot waits for it)
experiment::RobotCheck BoundedRobotCheck(const config::Experiment& e, std::chrono::milliseconds limit);

}  // namespace sigel::server
