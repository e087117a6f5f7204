// A robot ready to simulate: one read-only MuJoCo model shared by all workers, plus what the
// controller sees of it (sensor channels) and drives (actuators), in a fixed numbering.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sigel/common/enum_table.h"
#include "sigel/sim/mujoco_ptr.h"

namespace sigel::sim {

// --- definition (the [robot] table of an experiment) ------------------------

// what sigel adds to a model without actuators, on every hinge and slide joint of the robot:
// X(enumerator, name as robot.add_actuators spells it), in value order
#define SIGEL_ADDED_ACTUATORS(X) \
  X(kTorque, "torque")           \
  X(kPosition, "position")

enum class AddedActuators { SIGEL_ADDED_ACTUATORS(SIGEL_ENUMERATOR) };
inline constexpr auto kAddedActuators = SIGEL_ENUM_TABLE(AddedActuators, SIGEL_ADDED_ACTUATORS);

constexpr std::string_view AddedActuatorsName(AddedActuators a) { return kAddedActuators.Name(a); }
// throws InputError naming robot.add_actuators and the valid names
AddedActuators ParseAddedActuators(std::string_view name);

// s: SIGEL's physics step and control period
inline constexpr double kDefaultTimestep = 0.002;

struct RobotDef {
  std::string model = "quadruped";       // a built-in name, or a path to an MJCF, URDF or SIGEL .rrb file
  std::vector<std::string> lock_joints;  // joints frozen at their start angle (the stiff leg)
  std::string torso;                     // measured body; empty = the robot's root body
  std::string keyframe;                  // start pose; empty = the keyframe "home" if any, else qpos0
  double settle_time = 2.0;              // s of idle simulation to come to rest before the start; 0 = off
  bool sense_orientation = false;        // add torso pitch and roll channels
  bool sense_contacts = false;           // add one ground-contact channel per foot (leaf body)
  AddedActuators add_actuators = AddedActuators::kTorque;  // for a model without actuators
  double motor_torque = 0.0;  // force limit of the actuators sigel adds, N·m or N; 0 = auto
  // s: the physics step, also the controller's budget per step (the key simulation.timestep).
  // Load writes it into the model's opt.timestep, which is where everything reads it from.
  double timestep = kDefaultTimestep;
};

// largest settle_time accepted, s
inline constexpr double kMaxSettleTime = 600.0;

// --- what the controller sees and drives -------------------------------------

enum class ActuatorKind { kForce, kPosition };

struct ActuatorInfo {
  std::string name;
  ActuatorKind kind = ActuatorKind::kForce;
  double lo = -1.0;  // control range that MOVE's [-1, 1] maps onto
  double hi = 1.0;
  double rest = 0.0;  // control when idle: 0 for force; for position, the start angle (or keyframe ctrl)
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

// what channel c measures and the formula of its reading s in [0, 1], as Robot::ReadSensors
// computes it (the exported C controller's comments), e.g. "ground contact, s = 1 if touching else 0"
std::string DescribeReading(const SensorChannel& c);

// --- the start state ---------------------------------------------------------

// At rest: every degree of freedom of the robot slower than kRestSpeed (rad/s or m/s) for
// kRestSeconds of simulated time.
inline constexpr double kRestSpeed = 0.05;
inline constexpr double kRestSeconds = 0.2;

// how the start state came about: the start pose, then idle simulation until the robot is at
// rest or settle_time runs out (computed once, when the robot is loaded)
struct SettleReport {
  std::string pose;                    // "keyframe \"home\"" or "qpos0"
  std::vector<std::string> keyframes;  // the model's named keyframes (a hint when starting from qpos0)
  bool ran = false;                    // settle_time > 0
  bool at_rest = false;                // it came to rest in time
  double seconds = 0.0;                // simulated
  double torso_height = 0.0;           // of the start state, m
  double max_speed = 0.0;              // of the fastest degree of freedom at the end
  std::string fastest;                 // that degree of freedom: "joint NAME" or "the free root"
  bool fastest_linear = false;         // m/s, not rad/s
  std::string failure;                 // MuJoCo gave up while settling: the unsettled pose is the start

  // did not come to rest, or could not settle
  bool warning() const { return ran && (!at_rest || !failure.empty()); }
};

// one line: `keyframe "home", settled in 0.62 s at torso height 0.310 m`, or what went wrong
std::string DescribeSettle(const SettleReport& r);

// the name of a MuJoCo object (type an mjtObj), or fallback followed by its id where it has none
std::string ObjectName(const mjModel& m, int type, int id, const char* fallback);

// --- the robot --------------------------------------------------------------

class Robot {
 public:
  // built-in name or file path, stepped at def.timestep; throws InputError naming the file and
  // quoting MuJoCo's message
  static Robot Load(const RobotDef& def);

  const mjModel& model() const { return *model_; }
  double timestep() const;  // s: the model's opt.timestep
  const std::string& name() const { return name_; }
  const std::string& path() const { return path_; }
  int torso() const { return torso_; }
  double mass() const { return mass_; }
  std::span<const ActuatorInfo> actuators() const { return actuators_; }
  std::span<const SensorChannel> channels() const { return channels_; }
  std::span<const int> locked_joints() const { return locked_joints_; }
  // what a SIGEL .rrb robot states that sigel does not reproduce ("FILE:LINE: what"); else empty
  const std::vector<std::string>& not_reproduced() const { return not_reproduced_; }

  const SettleReport& settle() const { return settle_; }
  // FNV-1a 64 of the compiled model (MuJoCo's binary form) and the start state: what is
  // simulated, whichever file, include or mesh it came from (resume compares it)
  std::uint64_t ContentHash() const;

  // mj_resetData, the start state (settled), idle controls, mj_forward; allocates nothing
  void Reset(mjData& data) const;

  // one reading in [0, 1] per channel
  void ReadSensors(const mjData& data, std::span<double> out) const;

  // MOVE value in [-1, 1] -> control of actuator i
  double Control(int i, double value) const;

 private:
  // idle controls at the start pose, then the settle; fills settle_ and start_*
  void ComputeStartState(int key, double settle_time);

  ModelPtr model_;
  std::string name_;
  std::string path_;
  int torso_ = -1;
  double mass_ = 0.0;
  std::vector<ActuatorInfo> actuators_;
  std::vector<SensorChannel> channels_;
  std::vector<int> locked_joints_;
  std::vector<std::string> not_reproduced_;
  SettleReport settle_;
  // the start state of every episode
  std::vector<double> start_qpos_, start_qvel_, start_act_, start_mocap_pos_, start_mocap_quat_;
};

// --- built-in robots --------------------------------------------------------

// names of the robots in robots/ (the folder is SIGEL_ROBOTS_DIR, or the source tree's)
std::vector<std::string> BuiltinRobotNames();

// does robot.model name a built-in robot (no '/' and no '.'), rather than a file? Whether that
// robot exists is not asked: Robot::Load says so
bool IsBuiltinRobotName(std::string_view model);

// the model file of a built-in name, or `model` itself if it is not one
std::string ResolveRobotPath(const std::string& model);

}  // namespace sigel::sim
