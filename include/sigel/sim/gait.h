// How a robot walked, in the terms of the paper's section on walking strategies: which limbs
// swing and how far, how often, and how much of the time each stands on the ground. Worked out
// from an episode's Trajectory (its frames), for any model: a limb is a subtree of bodies hanging
// from the torso that holds a joint.
#pragma once

#include <string>
#include <vector>

#include "sigel/sim/robot.h"
#include "sigel/sim/trajectory.h"

namespace sigel::sim {

struct JointSwing {
  std::string name;
  double range = 0.0;   // max - min over the frames: degrees (hinge) or metres (slide)
  bool angular = true;  // hinge; false: slide
  bool locked = false;  // immobilised by [robot] lock_joints
  // share of its actuator's control range that the commands covered, 0..1; -1: no actuator
  double command_span = -1.0;
};

struct LimbGait {
  std::string name;                // the limb's first body, the torso's child
  std::vector<JointSwing> joints;  // its hinge and slide joints, in model order
  bool moves = false;              // a joint swung at least kMovingDegrees (or kMovingMetres)
  bool driven = false;             // a joint's commands covered at least kDrivenSpan of its range
  double period = 0.0;             // s, of its widest-swinging joint's oscillation; 0 = none seen
  double ground_share = 0.0;       // of the frames, those with a body of the limb on the ground
  int touchdowns = 0;              // landings after at least two frames off the ground
};

struct Gait {
  double seconds = 0.0;  // from the first frame to the last
  int frames = 0;
  double forward = 0.0;                                          // torso displacement along x, m
  double sideways = 0.0;                                         // along y, m
  double height_min = 0.0, height_mean = 0.0, height_max = 0.0;  // torso z, m
  double pitch_range = 0.0, roll_range = 0.0;                    // torso, degrees
  std::vector<LimbGait> limbs;                                   // in body order
};

inline constexpr double kMovingDegrees = 5.0;
inline constexpr double kMovingMetres = 0.01;
inline constexpr double kDrivenSpan = 0.1;

// needs a trajectory with frames (frame_rate > 0); the frame rate bounds the periods it can see
Gait DescribeGait(const Robot& robot, const Trajectory& trajectory);

// a few lines for a terminal: the torso, then one line per limb, "driven" (its commands swing it),
// "passive" (it swings, carried by the rest) or "still"
std::string FormatGait(const Gait& gait);

}  // namespace sigel::sim
