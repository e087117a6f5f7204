#include "sigel/sim/trajectory.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"

namespace sigel::sim {

Trajectory::Trajectory(const Robot& robot, double frame_rate, bool trace)
    : robot_(&robot), frame_period_(frame_rate > 0.0 ? 1.0 / frame_rate : 0.0), trace_(trace) {}

void Trajectory::Record(const mjData& data, std::span<const double> sensors) {
  const mjModel& m = robot_->model();
  if (frame_period_ > 0.0 && data.time + 1e-12 >= next_frame_) {
    frame_time_.push_back(data.time);
    for (int b = 1; b < m.nbody; ++b) {
      for (int k = 0; k < 3; ++k) poses_.push_back(data.xpos[3 * b + k]);
      for (int k = 0; k < 4; ++k) poses_.push_back(data.xquat[4 * b + k]);
    }
    qpos_.insert(qpos_.end(), data.qpos, data.qpos + m.nq);
    const std::size_t first = ground_.size();
    ground_.resize(first + static_cast<std::size_t>(m.nbody - 1), 0);
    for (int k = 0; k < data.ncon; ++k) {
      const int b1 = m.geom_bodyid[data.contact[k].geom1];
      const int b2 = m.geom_bodyid[data.contact[k].geom2];
      const bool w1 = m.body_weldid[b1] == 0;
      const bool w2 = m.body_weldid[b2] == 0;
      if (w1 != w2) ground_[first + static_cast<std::size_t>(w1 ? b2 : b1) - 1] = 1;
    }
    for (int b = 0; b < m.nmocap; ++b) {
      mocap_.insert(mocap_.end(), data.mocap_pos + 3 * b, data.mocap_pos + 3 * b + 3);
      mocap_.insert(mocap_.end(), data.mocap_quat + 4 * b, data.mocap_quat + 4 * b + 4);
    }
    next_frame_ += frame_period_;
  }
  if (control_min_.empty()) {
    control_min_.assign(data.ctrl, data.ctrl + m.nu);
    control_max_.assign(data.ctrl, data.ctrl + m.nu);
  }
  for (int a = 0; a < m.nu; ++a) {
    const auto i = static_cast<std::size_t>(a);
    control_min_[i] = std::min(control_min_[i], data.ctrl[a]);
    control_max_[i] = std::max(control_max_[i], data.ctrl[a]);
  }
  if (trace_) {
    step_time_.push_back(data.time);
    step_sensors_.insert(step_sensors_.end(), sensors.begin(), sensors.end());
    step_controls_.insert(step_controls_.end(), data.ctrl, data.ctrl + m.nu);
  }
}

void Trajectory::WriteJson(const std::string& path) const {
  const mjModel& m = robot_->model();
  nlohmann::json bodies = nlohmann::json::array();
  for (int b = 1; b < m.nbody; ++b) {
    const char* name = mj_id2name(&m, mjOBJ_BODY, b);
    bodies.push_back(name != nullptr ? name : fmt::format("body{}", b));
  }
  nlohmann::json frames = nlohmann::json::array();
  const std::size_t per_frame = static_cast<std::size_t>(m.nbody - 1) * 7;
  for (std::size_t f = 0; f < frame_time_.size(); ++f) {
    nlohmann::json pos = nlohmann::json::array();
    nlohmann::json quat = nlohmann::json::array();
    for (int b = 0; b < m.nbody - 1; ++b) {
      const double* p = poses_.data() + f * per_frame + static_cast<std::size_t>(b) * 7;
      pos.push_back({p[0], p[1], p[2]});
      quat.push_back({p[3], p[4], p[5], p[6]});
    }
    const auto nq = static_cast<std::ptrdiff_t>(m.nq);
    const auto q = qpos_.begin() + static_cast<std::ptrdiff_t>(f) * nq;
    frames.push_back({{"t", frame_time_[f]}, {"pos", pos}, {"quat", quat}, {"qpos", std::vector<double>(q, q + nq)}});
  }
  nlohmann::json j = {{"robot", robot_->name()},
                      {"timestep", m.opt.timestep},
                      {"frame_rate", frame_period_ > 0.0 ? 1.0 / frame_period_ : 0.0},
                      {"bodies", bodies},
                      {"frames", frames}};
  if (trace_) {
    nlohmann::json channels = nlohmann::json::array();
    for (const SensorChannel& c : robot_->channels()) channels.push_back(c.name);
    nlohmann::json actuators = nlohmann::json::array();
    for (const ActuatorInfo& a : robot_->actuators()) actuators.push_back(a.name);
    nlohmann::json steps = nlohmann::json::array();
    const std::size_t ns = robot_->channels().size();
    const auto nu = static_cast<std::size_t>(m.nu);
    for (std::size_t s = 0; s < step_time_.size(); ++s) {
      steps.push_back(
          {{"t", step_time_[s]},
           {"sensors", std::vector<double>(step_sensors_.begin() + static_cast<std::ptrdiff_t>(s * ns),
                                           step_sensors_.begin() + static_cast<std::ptrdiff_t>((s + 1) * ns))},
           {"ctrl", std::vector<double>(step_controls_.begin() + static_cast<std::ptrdiff_t>(s * nu),
                                        step_controls_.begin() + static_cast<std::ptrdiff_t>((s + 1) * nu))}});
    }
    j["trace"] = {{"sensors", channels}, {"actuators", actuators}, {"steps", steps}};
  }
  WriteTextFile(path, j.dump() + '\n');
}

}  // namespace sigel::sim
