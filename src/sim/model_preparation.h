// Loading any MJCF or URDF file so that sigel can drive it (private to sim): a model without
// actuators gets a torque motor on every hinge and slide joint, a fixed-base model gets a free
// base (lifted to stand on the floor), and a model without a plane gets a floor.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace sigel::sim {

struct PreparedModel {
  mjModel* model = nullptr;  // owned by the caller (mj_deleteModel)
  bool added_motors = false;
  bool added_free_base = false;
  bool added_floor = false;
};

// motor_torque: N·m (or N) of each added motor; 0 = half the robot's weight times its extent.
// Throws InputError naming the file and quoting MuJoCo's message.
PreparedModel PrepareModel(const std::string& path, double motor_torque);

}  // namespace sigel::sim
