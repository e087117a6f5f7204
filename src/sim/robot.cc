#include "sigel/sim/robot.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/hash.h"
#include "sigel/common/text_file.h"
#include "sigel/sigel13/rrb_mjcf.h"
#include "sigel/sim/mujoco_errors.h"
#include "sigel/sim/orientation.h"
#include "src/model/model_preparation.h"

namespace sigel::sim {

namespace {

std::filesystem::path RobotsDir() {
  if (const char* dir = std::getenv("SIGEL_ROBOTS_DIR"); dir != nullptr && *dir != '\0') return dir;
  return SIGEL_SOURCE_ROBOTS_DIR;
}

// the model's named keyframes, in order
std::vector<std::string> KeyframeNames(const mjModel& m) {
  std::vector<std::string> names;
  for (int k = 0; k < m.nkey; ++k) {
    if (const char* n = mj_id2name(&m, mjOBJ_KEY, k); n != nullptr && *n != '\0') names.push_back(n);
  }
  return names;
}

double Clamp01(double s) { return s > 0.0 ? (s < 1.0 ? s : 1.0) : 0.0; }

}  // namespace

// robot.h keeps the start state in doubles without seeing MuJoCo
static_assert(std::is_same_v<mjtNum, double>);

std::string ObjectName(const mjModel& m, int type, int id, const char* fallback) {
  const char* n = mj_id2name(&m, type, id);
  return n != nullptr && *n != '\0' ? n : fmt::format("{}{}", fallback, id);
}


std::uint64_t Robot::ContentHash() const {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(mj_sizeModel(model_.get())));
  mj_saveModel(model_.get(), nullptr, bytes.data(), static_cast<int>(bytes.size()));
  std::uint64_t h = Fnv1a64(bytes);
  for (const std::vector<double>* v :
       {&start_qpos_, &start_qvel_, &start_act_, &start_mocap_pos_, &start_mocap_quat_}) {
    h = Fnv1a64(std::span(reinterpret_cast<const std::uint8_t*>(v->data()), v->size() * sizeof(double)), h);
  }
  return h;
}

AddedActuators ParseAddedActuators(std::string_view name) {
  if (const auto a = kAddedActuators.Parse(name)) return *a;
  throw InputError(fmt::format("robot.add_actuators = \"{}\": unknown; one of {}", name, kAddedActuators.Join(", ")));
}

std::vector<std::string> BuiltinRobotNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(RobotsDir(), ec)) {
    if (entry.path().extension() == ".xml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool IsBuiltinRobotName(std::string_view model) {
  return model.find('/') == std::string_view::npos && model.find('.') == std::string_view::npos;
}

std::string ResolveRobotPath(const std::string& model) {
  if (IsBuiltinRobotName(model)) return (RobotsDir() / (model + ".xml")).string();
  return model;
}

namespace {

// the channels a model lists as "kind:name" words (sigel13/rrb_mjcf.h); "none" lists none
template <typename JointChannel>
std::vector<SensorChannel> ListedChannels(const mjModel& m, const std::string& list, const std::string& path,
                                          JointChannel joint_channel) {
  std::vector<SensorChannel> out;
  std::istringstream words(list);
  for (std::string word; words >> word;) {
    if (word == "none") continue;
    const std::size_t colon = word.find(':');
    const std::string kind = word.substr(0, colon);
    const std::string name = colon == std::string::npos ? "" : word.substr(colon + 1);
    const auto fail = [&](const std::string& why) {
      throw InputError(fmt::format("{}: custom text {}: \"{}\": {}", path, sigel13::kChannelsText, word, why));
    };
    if (kind == "joint") {
      const int j = mj_name2id(&m, mjOBJ_JOINT, name.c_str());
      if (j < 0 || !model::IsHingeOrSlide(m, j)) fail("no hinge or slide joint of that name");
      out.push_back(joint_channel(j));
    } else if (kind == "pitch" || kind == "roll" || kind == "contact") {
      const int b = mj_name2id(&m, mjOBJ_BODY, name.c_str());
      if (b <= 0) fail("no body of that name");
      if (kind == "contact") {
        out.push_back({name + "_contact", ChannelKind::kContact, b, 0.0, 1.0});
      } else {
        out.push_back(
            {name + "_" + kind, kind == "pitch" ? ChannelKind::kTorsoPitch : ChannelKind::kTorsoRoll, b, -90.0, 90.0});
      }
    } else {
      fail("expected joint:NAME, pitch:BODY, roll:BODY or contact:BODY");
    }
  }
  return out;
}

}  // namespace

double Robot::timestep() const { return model_->opt.timestep; }

Robot Robot::Load(const RobotDef& def) {
  const double timestep = def.timestep;
  InstallMujocoHandlers();
  Robot robot;
  robot.path_ = ResolveRobotPath(def.model);
  const bool builtin = IsBuiltinRobotName(def.model);
  if (builtin && !std::filesystem::is_regular_file(robot.path_)) {
    throw InputError(fmt::format("robot.model = \"{}\": no such built-in robot (built-in: {})", def.model,
                                 fmt::join(BuiltinRobotNames(), ", ")));
  }
  CheckInputFile(robot.path_, "robot model");
  if (!(timestep > 0.0)) throw InputError("simulation.timestep must be positive");
  model::PreparedModel prepared = model::PrepareModel(robot.path_, def, timestep);
  robot.model_ = std::move(prepared.model);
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
    info.name = ObjectName(m, mjOBJ_ACTUATOR, a, "actuator");
    info.kind = m.actuator_biastype[a] == mjBIAS_AFFINE ? ActuatorKind::kPosition : ActuatorKind::kForce;
    const int trn = m.actuator_trntype[a];
    if (trn == mjTRN_JOINT || trn == mjTRN_JOINTINPARENT) info.joint = m.actuator_trnid[2 * a];
    if (m.actuator_ctrllimited[a]) {
      info.lo = m.actuator_ctrlrange[2 * a];
      info.hi = m.actuator_ctrlrange[2 * a + 1];
    } else if (info.kind == ActuatorKind::kPosition && info.joint >= 0 && m.jnt_limited[info.joint]) {
      info.lo = m.jnt_range[2 * info.joint];
      info.hi = m.jnt_range[2 * info.joint + 1];
    }
    robot.actuators_.push_back(info);
  }
  if (robot.actuators_.empty()) {
    throw InputError(fmt::format("{}: the model has no actuators for MOVE to drive", robot.path_));
  }

  // sensor channels: those the model lists (custom text sigel.channels), else the angles of the
  // actuated joints; then the optional extras
  robot.not_reproduced_ = prepared.not_reproduced;
  const auto joint_channel = [&m](int joint) {
    SensorChannel c;
    c.name = ObjectName(m, mjOBJ_JOINT, joint, "joint");
    c.id = joint;
    const bool limited = m.jnt_limited[joint] && m.jnt_range[2 * joint] < m.jnt_range[2 * joint + 1];
    c.lo = limited ? m.jnt_range[2 * joint] : -std::numbers::pi;
    c.hi = limited ? m.jnt_range[2 * joint + 1] : std::numbers::pi;
    return c;
  };
  if (const int text = mj_name2id(&m, mjOBJ_TEXT, sigel13::kChannelsText); text >= 0) {
    robot.channels_ = ListedChannels(m, std::string(m.text_data + m.text_adr[text]), robot.path_, joint_channel);
  } else {
    for (const ActuatorInfo& a : robot.actuators_) {
      if (a.joint >= 0 && model::IsHingeOrSlide(m, a.joint)) robot.channels_.push_back(joint_channel(a.joint));
    }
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
        robot.channels_.push_back(
            {ObjectName(m, mjOBJ_BODY, b, "body") + "_contact", ChannelKind::kContact, b, 0.0, 1.0});
      }
    }
  }

  // the start pose: the keyframe named, else "home", else qpos0
  const int key = mj_name2id(&m, mjOBJ_KEY, def.keyframe.empty() ? "home" : def.keyframe.c_str());
  if (!def.keyframe.empty() && key < 0) {
    const std::vector<std::string> keys = KeyframeNames(m);
    throw InputError(
        fmt::format("{}: robot.keyframe = \"{}\": no such keyframe ({})", robot.path_, def.keyframe,
                    keys.empty() ? "the model names none" : fmt::format("keyframes: {}", fmt::join(keys, ", "))));
  }
  const mjtNum* start_qpos = key >= 0 ? m.key_qpos + static_cast<std::ptrdiff_t>(key) * m.nq : m.qpos0;

  // the stiff leg: zero range at the start angle, and no drive on those joints
  for (const std::string& joint : def.lock_joints) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, joint.c_str());
    if (j < 0 || !model::IsHingeOrSlide(m, j)) {
      throw InputError(
          fmt::format("{}: robot.lock_joints: \"{}\" is no hinge or slide joint of the model", robot.path_, joint));
    }
    const double q0 = start_qpos[m.jnt_qposadr[j]];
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
  robot.ComputeStartState(key, def.settle_time);
  return robot;
}

void Robot::ComputeStartState(int key, double settle_time) {
  const mjModel& m = *model_;
  const DataPtr owned = MakeData(m);
  if (!owned) throw InputError(path_ + ": MuJoCo could not allocate simulation data");
  mjData& d = *owned;
  settle_ = SettleReport{};
  settle_.pose = key >= 0 ? fmt::format("keyframe \"{}\"", mj_id2name(&m, mjOBJ_KEY, key)) : "qpos0";
  settle_.keyframes = KeyframeNames(m);
  auto start = [&m, &d, key] {
    mj_resetData(&m, &d);
    if (key >= 0) mj_resetDataKeyframe(&m, &d, key);
    mj_forward(&m, &d);
  };
  if (!GuardMujoco(start)) {
    throw InputError(fmt::format("{}: MuJoCo cannot compute the start pose: {}", path_, LastMujocoError()));
  }

  // idle controls: a force actuator rests at 0, a position actuator holds the start pose (the
  // keyframe's ctrl where it gives one; MuJoCo stores an absent ctrl as zeros)
  bool key_ctrl = false;
  for (int a = 0; key >= 0 && a < m.nu; ++a) key_ctrl = key_ctrl || m.key_ctrl[key * m.nu + a] != 0.0;
  for (int a = 0; a < m.nu; ++a) {
    ActuatorInfo& info = actuators_[static_cast<std::size_t>(a)];
    double rest = 0.0;
    if (info.kind == ActuatorKind::kPosition) {
      // the control at which gain * ctrl + bias0 + bias1 * length is no force
      const double gain = m.actuator_gainprm[a * mjNGAIN];
      const double* bias = m.actuator_biasprm + a * mjNBIAS;
      if (key_ctrl) {
        rest = m.key_ctrl[key * m.nu + a];
      } else if (gain != 0.0) {
        rest = -(bias[0] + bias[1] * d.actuator_length[a]) / gain;
      }
    }
    info.rest = std::clamp(rest, std::min(info.lo, info.hi), std::max(info.lo, info.hi));
    d.ctrl[a] = info.rest;
    // a filtered actuator starts at its rest output
    if (m.actuator_dyntype[a] == mjDYN_FILTER && a - (m.nu - m.na) >= 0) d.act[a - (m.nu - m.na)] = info.rest;
  }
  auto keep = [&] {
    start_qpos_.assign(d.qpos, d.qpos + m.nq);
    start_qvel_.assign(d.qvel, d.qvel + m.nv);
    start_act_.assign(d.act, d.act + m.na);
    start_mocap_pos_.assign(d.mocap_pos, d.mocap_pos + 3 * m.nmocap);
    start_mocap_quat_.assign(d.mocap_quat, d.mocap_quat + 4 * m.nmocap);
  };
  keep();

  // settle: idle until every degree of freedom of the robot has been slow for kRestSeconds
  settle_.ran = settle_time > 0.0;
  const int root = m.body_rootid[torso_];
  const auto steps = static_cast<std::int64_t>(std::llround(settle_time / m.opt.timestep));
  const auto calm_steps = std::max<std::int64_t>(1, std::llround(kRestSeconds / m.opt.timestep));
  std::int64_t calm = 0;
  int fastest = -1;  // the fastest degree of freedom at the last step
  TakeMujocoWarning();
  auto step = [&m, &d] { mj_step(&m, &d); };
  for (std::int64_t k = 0; k < steps && !settle_.at_rest; ++k) {
    if (!GuardMujoco(step)) {
      settle_.failure = LastMujocoError();
      break;
    }
    if (AnyMujocoWarning(d)) {
      settle_.failure = "MuJoCo warned: " + TakeMujocoWarning();
      break;
    }
    const mjtNum* p = d.xpos + 3 * torso_;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      settle_.failure = "the state became non-finite";
      break;
    }
    settle_.max_speed = 0.0;
    fastest = -1;
    for (int v = 0; v < m.nv; ++v) {
      if (m.body_rootid[m.dof_bodyid[v]] != root || std::abs(d.qvel[v]) <= settle_.max_speed) continue;
      settle_.max_speed = std::abs(d.qvel[v]);
      fastest = v;
    }
    calm = settle_.max_speed < kRestSpeed ? calm + 1 : 0;
    settle_.at_rest = calm >= calm_steps;
  }
  TakeMujocoWarning();
  if (fastest >= 0) {
    const int j = m.dof_jntid[fastest];
    const char* name = mj_id2name(&m, mjOBJ_JOINT, j);
    settle_.fastest = name != nullptr && *name != '\0' ? fmt::format("joint {}", name)
                      : m.jnt_type[j] == mjJNT_FREE    ? "the free root"
                                                       : fmt::format("joint {}", j);
    settle_.fastest_linear =
        m.jnt_type[j] == mjJNT_SLIDE || (m.jnt_type[j] == mjJNT_FREE && fastest - m.jnt_dofadr[j] < 3);
  }
  settle_.seconds = d.time;
  if (settle_.failure.empty()) keep();
  Reset(d);
  settle_.torso_height = d.xpos[3 * torso_ + 2];
}

std::string DescribeSettle(const SettleReport& r) {
  // a model that names keyframes but none "home" starts from qpos0, often lying down: say so
  const std::string height = fmt::format(
      "torso height {:.3f} m{}", r.torso_height,
      r.pose == "qpos0" && !r.keyframes.empty()
          ? fmt::format(" (the model's keyframes: {}; robot.keyframe starts from one)", fmt::join(r.keyframes, ", "))
          : "");
  if (!r.ran) return fmt::format("{}, not settled (robot.settle_time = 0), {}", r.pose, height);
  if (!r.failure.empty()) {
    return fmt::format("{}, could not settle after {:.2f} s ({}), so starts unsettled at {}", r.pose, r.seconds,
                       r.failure, height);
  }
  if (!r.at_rest) {
    return fmt::format("{}, did not come to rest in {:.3g} s (max speed {:.3g} {} at {}), {}", r.pose, r.seconds,
                       r.max_speed, r.fastest_linear ? "m/s" : "rad/s", r.fastest, height);
  }
  return fmt::format("{}, settled in {:.2f} s at {}", r.pose, r.seconds, height);
}

void Robot::Reset(mjData& data) const {
  const mjModel& m = *model_;
  mj_resetData(&m, &data);
  std::copy(start_qpos_.begin(), start_qpos_.end(), data.qpos);
  std::copy(start_qvel_.begin(), start_qvel_.end(), data.qvel);
  std::copy(start_act_.begin(), start_act_.end(), data.act);
  std::copy(start_mocap_pos_.begin(), start_mocap_pos_.end(), data.mocap_pos);
  std::copy(start_mocap_quat_.begin(), start_mocap_quat_.end(), data.mocap_quat);
  for (std::size_t a = 0; a < actuators_.size(); ++a) data.ctrl[a] = actuators_[a].rest;
  mj_forward(&m, &data);
}

namespace {
// a pitch or roll of -90 .. 90 degrees reads 0 .. 1; DescribeReading states the same numbers
constexpr double kAngleOffset = 90.0;
constexpr double kAngleSpan = 180.0;
}  // namespace

// each case states the formula of the same case of ReadSensors below: change them together
std::string DescribeReading(const SensorChannel& c) {
  switch (c.kind) {
    case ChannelKind::kJointAngle:
      return fmt::format("joint position q, s = (q - ({:.9g})) / ({:.9g} - ({:.9g}))", c.lo, c.hi, c.lo);
    case ChannelKind::kTorsoPitch:
      return fmt::format("torso pitch in degrees, s = (pitch + {:g}) / {:g}", kAngleOffset, kAngleSpan);
    case ChannelKind::kTorsoRoll:
      return fmt::format("torso roll in degrees, s = (roll + {:g}) / {:g}", kAngleOffset, kAngleSpan);
    case ChannelKind::kContact:
      return "ground contact, s = 1 if touching else 0";
  }
  return "";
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
        out[i] = Clamp01(((c.kind == ChannelKind::kTorsoPitch ? pr[0] : pr[1]) + kAngleOffset) / kAngleSpan);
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
