// A SIGEL 1.3 robot (.rrb, rrb_robot.h) assembled as MJCF (docs/sigel13.md#robots-rrb-with-wrl-meshes): each link a
// body with its .wrl mesh inline and the material's density (MuJoCo integrates mass and inertia
// from the mesh), bodies placed so that every joint's axes coincide and its hand directions
// enclose the joint's initial angle, hinge (or slide) joints with their limits, a motor per drive in drive
// order and the sensors as SENSE channels in sensor order, so that SIGEL's numbering holds.
#pragma once

#include <string>
#include <vector>

#include "sigel/sigel13/rrb_robot.h"

namespace sigel::sigel13 {

struct RrbMjcf {
  std::string xml;
  std::vector<std::string> not_reproduced;  // the reader's list and the assembly's: "FILE:LINE: what"
  std::vector<std::string> sources;         // the files it was made of: the .rrb, then its meshes
};

// whether a model path names a SIGEL robot: it ends in .rrb, in any case
bool IsRrbPath(const std::string& path);

// the SENSE channels of a model, in order, as a custom text element: "joint:NAME", "pitch:BODY",
// "roll:BODY" or "contact:BODY", separated by spaces (read by Robot::Load for any MJCF)
inline constexpr const char* kChannelsText = "sigel.channels";

// reads the meshes relative to the .rrb's folder; throws InputError naming the file and line: a
// mesh that cannot be read, a link not joined to the torso, a link reached by two joints, a
// joint whose axis points coincide or whose hand point lies on its axis
RrbMjcf ConvertRrb(const RrbRobot& robot, const std::string& rrb_path);

// ReadRrb then ConvertRrb
RrbMjcf ReadRrbAsMjcf(const std::string& rrb_path);

}  // namespace sigel::sigel13
