// What an episode can record for replay, video and verification: the pose of every body and the
// joint positions (qpos, plus mocap bodies) and which bodies touch the ground, at a fixed frame
// rate, the range of every actuator's control over all steps, and optionally the per-step
// sensor readings and actuator controls.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sigel/sim/mujoco_types.h"
#include "sigel/sim/robot.h"

namespace sigel::sim {

class Trajectory {
 public:
  // frame_rate in frames per simulated second; trace = also keep every step's sensors and controls
  Trajectory(const Robot& robot, double frame_rate, bool trace);

  // called by Episode::Run: once after the reset (step 0) and after every step
  void Record(const mjData& data, std::span<const double> sensors);

  std::size_t frames() const { return frame_time_.size(); }
  std::size_t traced_steps() const { return step_time_.size(); }
  // traced rows, one per Record call (the first is after the reset): the sensor readings the
  // VM saw during that step and the controls applied in it
  const std::vector<double>& sensors() const { return step_sensors_; }
  const std::vector<double>& controls() const { return step_controls_; }
  // per frame and body (world excluded): x y z, then the quaternion w x y z
  const std::vector<double>& poses() const { return poses_; }
  // per frame: the model's nq joint positions, from which mj_kinematics rebuilds the whole pose
  const std::vector<double>& qpos() const { return qpos_; }
  // per frame and body (world excluded): 1 where one of its geoms touches the ground, a geom of
  // the world or of a body welded to it
  const std::vector<std::uint8_t>& ground_contacts() const { return ground_; }
  // per actuator: the lowest and the highest control applied in any recorded step (empty before
  // the first Record)
  const std::vector<double>& control_min() const { return control_min_; }
  const std::vector<double>& control_max() const { return control_max_; }
  // per frame and mocap body: x y z, then the quaternion w x y z (empty without mocap bodies)
  const std::vector<double>& mocap() const { return mocap_; }
  // simulated time of each frame and of each traced row, s
  const std::vector<double>& frame_times() const { return frame_time_; }
  const std::vector<double>& step_times() const { return step_time_; }

  // JSON: robot, timestep, bodies, frames [{t, pos: [[x,y,z]...], quat: [[w,x,y,z]...], qpos: [...]}],
  // trace
  void WriteJson(const std::string& path) const;

 private:
  const Robot* robot_;
  double frame_period_;
  bool trace_;
  double next_frame_ = 0.0;
  std::vector<double> frame_time_;
  std::vector<double> poses_;         // per frame: nbody - 1 bodies x (3 position + 4 quaternion)
  std::vector<double> qpos_;          // per frame: nq
  std::vector<double> mocap_;         // per frame: nmocap x (3 position + 4 quaternion)
  std::vector<std::uint8_t> ground_;  // per frame: nbody - 1
  std::vector<double> control_min_;
  std::vector<double> control_max_;
  std::vector<double> step_time_;
  std::vector<double> step_sensors_;
  std::vector<double> step_controls_;
};

}  // namespace sigel::sim
