#include "sigel/sim/robot.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/sim/mujoco_errors.h"
#include "src/sim/model_preparation.h"

namespace sigel::sim {

namespace {

std::filesystem::path RobotsDir() {
  if (const char* dir = std::getenv("SIGEL_ROBOTS_DIR"); dir != nullptr && *dir != '\0') return dir;
  return SIGEL_SOURCE_ROBOTS_DIR;
}

std::string NameOf(const mjModel& m, mjtObj type, int id, const char* fallback) {
  const char* n = mj_id2name(&m, type, id);
  return n != nullptr && *n != '\0' ? n : fmt::format("{}{}", fallback, id);
}

double Clamp01(double s) { return s > 0.0 ? (s < 1.0 ? s : 1.0) : 0.0; }

// torso pitch and roll in degrees from its orientation quaternion (z up)
std::array<double, 2> PitchRoll(const mjtNum* q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  return {pitch * 180.0 / std::numbers::pi, roll * 180.0 / std::numbers::pi};
}

}  // namespace

std::vector<std::string> BuiltinRobotNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(RobotsDir(), ec)) {
    if (entry.path().extension() == ".xml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string ResolveRobotPath(const std::string& model) {
  if (model.find('/') == std::string::npos && model.find('.') == std::string::npos) {
    return (RobotsDir() / (model + ".xml")).string();
  }
  return model;
}

Robot Robot::Load(const RobotDef& def, double timestep) {
  InstallMujocoHandlers();
  Robot robot;
  robot.path_ = ResolveRobotPath(def.model);
  const bool builtin = robot.path_ != def.model;
  if (!std::filesystem::is_regular_file(robot.path_)) {
    if (builtin) {
      throw InputError(fmt::format("robot.model = \"{}\": no such built-in robot (built-in: {})", def.model,
                                   fmt::join(BuiltinRobotNames(), ", ")));
    }
    throw InputError(fmt::format("{}: robot model file not found", robot.path_));
  }
  if (!(timestep > 0.0)) throw InputError("simulation.timestep must be positive");
  const PreparedModel prepared = PrepareModel(robot.path_, def);
  robot.model_.reset(prepared.model);
  mjModel& m = *robot.model_;
  m.opt.timestep = timestep;
  // the model's own name (MuJoCo keeps it first in `names`), else the file's
  const std::string own_name = m.names;
  robot.name_ = builtin                                          ? def.model
                : own_name.empty() || own_name == "MuJoCo Model" ? std::filesystem::path(robot.path_).stem().string()
                                                                 : own_name;

  // measured body: named, or the robot's root body
  robot.torso_ = def.torso.empty() ? prepared.root : mj_name2id(&m, mjOBJ_BODY, def.torso.c_str());
  for (int b = 1; b < m.nbody; ++b) {
    if (m.body_rootid[b] == prepared.root) robot.mass_ += m.body_mass[b];
  }

  // actuators from the model
  for (int a = 0; a < m.nu; ++a) {
    ActuatorInfo info;
    info.name = NameOf(m, mjOBJ_ACTUATOR, a, "actuator");
    info.kind = m.actuator_biastype[a] == mjBIAS_AFFINE ? ActuatorKind::kPosition : ActuatorKind::kForce;
    if (m.actuator_trntype[a] == mjTRN_JOINT) info.joint = m.actuator_trnid[2 * a];
    if (m.actuator_ctrllimited[a]) {
      info.lo = m.actuator_ctrlrange[2 * a];
      info.hi = m.actuator_ctrlrange[2 * a + 1];
    } else if (info.kind == ActuatorKind::kPosition && info.joint >= 0 && m.jnt_limited[info.joint]) {
      info.lo = m.jnt_range[2 * info.joint];
      info.hi = m.jnt_range[2 * info.joint + 1];
    }
    info.rest = info.kind == ActuatorKind::kPosition && info.joint >= 0 ? m.qpos0[m.jnt_qposadr[info.joint]]
                                                                        : std::clamp(0.0, info.lo, info.hi);
    robot.actuators_.push_back(info);
  }
  if (robot.actuators_.empty()) {
    throw InputError(fmt::format("{}: the model has no actuators for MOVE to drive", robot.path_));
  }

  // sensor channels: the angles of the actuated joints, then the optional extras
  for (const ActuatorInfo& a : robot.actuators_) {
    if (a.joint < 0 || !IsHingeOrSlide(m, a.joint)) continue;
    SensorChannel c;
    c.name = NameOf(m, mjOBJ_JOINT, a.joint, "joint");
    c.id = a.joint;
    const bool limited = m.jnt_limited[a.joint] && m.jnt_range[2 * a.joint] < m.jnt_range[2 * a.joint + 1];
    c.lo = limited ? m.jnt_range[2 * a.joint] : -std::numbers::pi;
    c.hi = limited ? m.jnt_range[2 * a.joint + 1] : std::numbers::pi;
    robot.channels_.push_back(c);
  }
  if (def.sense_orientation) {
    robot.channels_.push_back({"torso_pitch", ChannelKind::kTorsoPitch, robot.torso_, -90.0, 90.0});
    robot.channels_.push_back({"torso_roll", ChannelKind::kTorsoRoll, robot.torso_, -90.0, 90.0});
  }
  if (def.sense_contacts) {
    for (int b = 1; b < m.nbody; ++b) {
      bool leaf = true;
      for (int c = b + 1; c < m.nbody; ++c) leaf = leaf && m.body_parentid[c] != b;
      if (leaf && m.body_geomnum[b] > 0 && b != robot.torso_) {
        robot.channels_.push_back({NameOf(m, mjOBJ_BODY, b, "body") + "_contact", ChannelKind::kContact, b, 0.0, 1.0});
      }
    }
  }

  // the stiff leg: zero range at the start angle, and no drive on those joints
  for (const std::string& joint : def.lock_joints) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, joint.c_str());
    if (j < 0 || !IsHingeOrSlide(m, j)) {
      throw InputError(
          fmt::format("{}: robot.lock_joints: \"{}\" is no hinge or slide joint of the model", robot.path_, joint));
    }
    const double q0 = m.qpos0[m.jnt_qposadr[j]];
    m.jnt_limited[j] = 1;
    m.jnt_range[2 * j] = q0;
    m.jnt_range[2 * j + 1] = q0;
    // as stiff as the integrator allows, so that the leg carries load without giving
    m.jnt_solref[mjNREF * j] = 2.0 * timestep;
    m.jnt_solref[mjNREF * j + 1] = 1.0;
    m.jnt_solimp[mjNIMP * j] = 0.99;
    m.jnt_solimp[mjNIMP * j + 1] = 0.999;
    for (int a = 0; a < m.nu; ++a) {
      if (robot.actuators_[static_cast<std::size_t>(a)].joint == j) m.actuator_gear[6 * a] = 0.0;
    }
    robot.locked_joints_.push_back(j);
  }
  robot.home_key_ = mj_name2id(&m, mjOBJ_KEY, "home");
  return robot;
}

void Robot::Reset(mjData& data) const {
  const mjModel& m = *model_;
  mj_resetData(&m, &data);
  if (home_key_ >= 0) mj_resetDataKeyframe(&m, &data, home_key_);
  for (std::size_t a = 0; a < actuators_.size(); ++a) data.ctrl[a] = actuators_[a].rest;
  mj_forward(&m, &data);
}

void Robot::ReadSensors(const mjData& data, std::span<double> out) const {
  const mjModel& m = *model_;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const SensorChannel& c = channels_[i];
    switch (c.kind) {
      case ChannelKind::kJointAngle:
        out[i] = Clamp01((data.qpos[m.jnt_qposadr[c.id]] - c.lo) / (c.hi - c.lo));
        break;
      case ChannelKind::kTorsoPitch:
      case ChannelKind::kTorsoRoll: {
        const auto pr = PitchRoll(data.xquat + 4 * c.id);
        out[i] = Clamp01(((c.kind == ChannelKind::kTorsoPitch ? pr[0] : pr[1]) + 90.0) / 180.0);
        break;
      }
      case ChannelKind::kContact: {
        double touching = 0.0;
        for (int k = 0; k < data.ncon && touching == 0.0; ++k) {
          const int b1 = m.geom_bodyid[data.contact[k].geom1];
          const int b2 = m.geom_bodyid[data.contact[k].geom2];
          if ((b1 == c.id && b2 == 0) || (b2 == c.id && b1 == 0)) touching = 1.0;
        }
        out[i] = touching;
        break;
      }
    }
  }
}

double Robot::Control(int i, double value) const {
  const ActuatorInfo& a = actuators_[static_cast<std::size_t>(i)];
  return a.lo + (value + 1.0) * 0.5 * (a.hi - a.lo);
}

}  // namespace sigel::sim
