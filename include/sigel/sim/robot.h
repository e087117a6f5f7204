// A robot ready to simulate: one read-only MuJoCo model shared by all workers, plus what the
// controller sees of it (sensor channels) and drives (actuators), in a fixed numbering.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sigel::sim {

// --- definition (the [robot] table of an experiment) ------------------------

struct RobotDef {
  std::string model = "quadruped";       // a built-in name, or a path to an MJCF file
  std::vector<std::string> lock_joints;  // joints frozen at their start angle (the stiff leg)
  std::string torso;                     // measured body; empty = the robot's root body
  bool sense_orientation = false;        // add torso pitch and roll channels
  bool sense_contacts = false;           // add one ground-contact channel per foot (leaf body)
  double motor_torque = 0.0;             // of motors sigel adds to a model without actuators; 0 = auto
};

// --- what the controller sees and drives -------------------------------------

enum class ActuatorKind { kForce, kPosition };

struct ActuatorInfo {
  std::string name;
  ActuatorKind kind = ActuatorKind::kForce;
  double lo = -1.0;  // control range that MOVE's [-1, 1] maps onto
  double hi = 1.0;
  double rest = 0.0;  // control when idle: 0 for force, the start angle for position
  int joint = -1;     // transmission joint, -1 if none
};

enum class ChannelKind { kJointAngle, kTorsoPitch, kTorsoRoll, kContact };

struct SensorChannel {
  std::string name;
  ChannelKind kind = ChannelKind::kJointAngle;
  int id = -1;  // joint (angle) or body (contact)
  double lo = 0.0;
  double hi = 0.0;
};

// --- the robot --------------------------------------------------------------

class Robot {
 public:
  // built-in name or file path; throws InputError naming the file and quoting MuJoCo's message
  static Robot Load(const RobotDef& def, double timestep);

  const mjModel& model() const { return *model_; }
  const std::string& name() const { return name_; }
  const std::string& path() const { return path_; }
  int torso() const { return torso_; }
  double mass() const { return mass_; }
  std::span<const ActuatorInfo> actuators() const { return actuators_; }
  std::span<const SensorChannel> channels() const { return channels_; }
  std::span<const int> locked_joints() const { return locked_joints_; }

  // mj_resetData, start pose (keyframe "home" if present), idle controls, mj_forward
  void Reset(mjData& data) const;

  // one reading in [0, 1] per channel
  void ReadSensors(const mjData& data, std::span<double> out) const;

  // MOVE value in [-1, 1] -> control of actuator i
  double Control(int i, double value) const;

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };

  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::string name_;
  std::string path_;
  int torso_ = -1;
  int home_key_ = -1;
  double mass_ = 0.0;
  std::vector<ActuatorInfo> actuators_;
  std::vector<SensorChannel> channels_;
  std::vector<int> locked_joints_;
};

// --- built-in robots --------------------------------------------------------

// names of the robots in robots/ (the folder is SIGEL_ROBOTS_DIR, or the source tree's)
std::vector<std::string> BuiltinRobotNames();

// the model file of a built-in name, or `model` itself if it is not one
std::string ResolveRobotPath(const std::string& model);

}  // namespace sigel::sim
