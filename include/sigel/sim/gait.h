// How a robot walked, in the terms of the paper's section on walking strategies: which limbs
// swing and how far, whether their commands drive them, how often they swing, and how much of
// the time each stands on the ground. Worked out from an episode's Trajectory, for any model.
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
  // the widest share of its control range over which an actuator moving this joint (through the
  // joint, a fixed tendon over it, or a site or spatial tendon on its body) was commanded, 0..1;
  // -1: no actuator moves it
  double command_span = -1.0;
};

// A limb is a chain of bodies hanging from the torso that holds a hinge or slide joint, cut where
// it branches: a body with two or more jointed subtrees (a pelvis) ends its chain, and each
// subtree is a limb of its own. It is named after its first body.
struct LimbGait {
  std::string name;
  std::vector<JointSwing> joints;  // its hinge and slide joints, in model order
  bool moves = false;              // a joint swung at least kMovingDegrees (or kMovingMetres)
  bool driven = false;             // an unlocked joint's command_span is at least kDrivenSpan
  double period = 0.0;             // s, of its widest-swinging joint's oscillation; 0 = none seen
  double ground_share = 0.0;       // of the frames, those with a body of the limb on the ground
  int touchdowns = 0;              // landings after at least kMinFlightSeconds in the air
};

struct Gait {
  int frames = 0;                                                // described: up to the first with a non-finite pose
  int recorded = 0;                                              // in the trajectory
  double seconds = 0.0;                                          // from the first described frame to the last
  double forward = 0.0;                                          // torso displacement along x, m
  double sideways = 0.0;                                         // along y, m
  double height_min = 0.0, height_mean = 0.0, height_max = 0.0;  // torso z, m
  double pitch_range = 0.0, roll_range = 0.0;                    // torso, degrees
  std::vector<LimbGait> limbs;                                   // in body order; empty below two described frames
};

inline constexpr double kMovingDegrees = 5.0;
inline constexpr double kMovingMetres = 0.01;
inline constexpr double kDrivenSpan = 0.1;
inline constexpr double kMinFlightSeconds = 0.05;

// the trajectory of an episode of this robot; the frame rate bounds the periods it can see
Gait DescribeGait(const Robot& robot, const Trajectory& trajectory);

// a few lines for a terminal: the torso, then per limb "driven" (its commands swing it),
// "passive" (it swings, carried by the rest) or "still"; a gait of under two frames says so
std::string FormatGait(const Gait& gait);

}  // namespace sigel::sim
