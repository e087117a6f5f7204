// SIGEL 1.3's robot description (.rrb; its statements in docs/sigel13.md#the-rrb-format) as data: materials,
// links with their meshes and named points, joints between point triples, drives and sensors,
// each kind in declaration order (the numbering SENSE and MOVE select by). Statements with no
// equivalent in sigel are listed in `not_reproduced`, never dropped silently.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sigel::sigel13 {

// the kinds of joint, drive and sensor, each with the names the file gives them in enumerator order
enum class RrbJointKind { kRotational, kTranslational, kCylindrical };
inline constexpr std::array<std::string_view, 3> kRrbJointKinds{"rotational", "translational", "cylindrical"};
enum class RrbDriveKind { kForce, kRelative, kAbsolute, kSimpleServo };
inline constexpr std::array<std::string_view, 4> kRrbDriveKinds{"force", "relative", "absolute", "simpleservo"};
enum class RrbSensorKind { kJoint, kPitch, kRoll, kContact };
inline constexpr std::array<std::string_view, 4> kRrbSensorKinds{"joint", "pitch", "roll", "contact"};

inline std::string_view Name(RrbJointKind k) { return kRrbJointKinds[static_cast<std::size_t>(k)]; }
inline std::string_view Name(RrbDriveKind k) { return kRrbDriveKinds[static_cast<std::size_t>(k)]; }
inline std::string_view Name(RrbSensorKind k) { return kRrbSensorKinds[static_cast<std::size_t>(k)]; }

struct RrbMaterial {
  std::string name;
  double density = 1.0;
  std::array<double, 3> colour = {0.7, 0.7, 0.7};
  int line = 0;
};

struct RrbLink {
  std::string name;
  bool torso = false;
  std::string geometry;  // the .wrl file, as written
  std::string material;
  std::vector<std::pair<std::string, std::array<double, 3>>> points;
  int line = 0;
};

// one side of a joint: the link and its three points (on the axis, along it, the zero direction)
struct RrbSide {
  std::string link, base, dir, hand;
};

struct RrbJoint {
  std::string name;
  RrbJointKind kind = RrbJointKind::kRotational;
  RrbSide a, b;
  double minimal = 0.0, maximal = 0.0, init = 0.0;  // degrees (lengths for translational)
  int line = 0;
};

struct RrbDrive {
  std::string name;
  RrbDriveKind kind = RrbDriveKind::kForce;
  std::string joint;
  double minimal_force = 0.0, maximal_force = 0.0;
  int line = 0;
};

struct RrbSensor {
  std::string name;
  RrbSensorKind kind = RrbSensorKind::kJoint;
  std::string target;  // a joint's name for kJoint, else a link's
  int line = 0;
};

struct RrbRobot {
  std::vector<RrbMaterial> materials;
  std::vector<RrbLink> links;
  std::vector<RrbJoint> joints;
  std::vector<RrbDrive> drives;
  std::vector<RrbSensor> sensors;
  std::vector<std::string> not_reproduced;  // "FILE:LINE: what, and why"
};

// throws InputError naming the file and line: syntax, an unknown statement, a name that is not
// defined (material, link, point, joint), no torso or two
RrbRobot ParseRrb(std::string_view text, const std::string& source);
RrbRobot ReadRrb(const std::string& path);

}  // namespace sigel::sigel13
