// Loading any MJCF or URDF file so that sigel can drive it (private to sim): a model without
// actuators gets a torque motor or a position servo on every hinge and slide joint of the robot,
// a robot whose root body has no degrees of freedom gets a free joint (lifted to stand on the
// floor), a model without a plane gets a floor, and a URDF's meshes are found wherever its paths
// point. A SIGEL 1.3 robot (.rrb) is assembled as MJCF first (sigel13/rrb_mjcf.h).
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "sigel/sim/mujoco_ptr.h"
#include "sigel/sim/robot.h"

namespace sigel::model {

struct PreparedModel {
  sim::ModelPtr model;
  int root = -1;  // the robot's root body (see RobotRoot)
  bool added_actuators = false;
  bool added_free_base = false;
  bool added_floor = false;
  std::vector<std::string> not_reproduced;  // a SIGEL .rrb robot's statements without equivalent
};

// uses def.torso, def.add_actuators and def.motor_torque; `timestep` bounds the added servos'
// stiffness. Throws InputError naming the file and quoting MuJoCo's message.
PreparedModel PrepareModel(const std::string& path, const sim::RobotDef& def, double timestep);

bool IsHingeOrSlide(const mjModel& m, int joint);

// the root body (a child of the world) of the robot: that of the body named `torso`, else the
// one whose subtree holds every joint the actuators move (every hinge and slide joint in a model
// without actuators). Throws InputError naming `path` when none or several roots qualify.
int RobotRoot(const mjModel& m, const std::string& torso, const std::string& path);

}  // namespace sigel::model
