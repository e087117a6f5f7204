// SIGEL 1.3's .rrb robots (docs/sigel13.md#the-rrb-format) read as data, in declaration order, with what has no
// equivalent listed rather than dropped.
#include "sigel/sigel13/rrb_robot.h"

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sigel/common/error.h"

namespace sigel::sigel13 {
namespace {

constexpr const char* kTwoLinks = R"(material metal {
  density 2;
  colour red 1 green 0.5 blue 0;
  friction 0.3 on metal;
}
scaleall 2;
link base {
  torso;
  geometry "base.wrl";
  material metal;
  point axisBase=(0,0,0);
  point axisDir=(0,1,0);
  point hand=(1,0,0);
}
link arm {
  geometry "arm.wrl";
  material metal;
  point b=(0,0,0); point d=(0,1,0); point h=(1, 0, -2.5e-1);
}
joint rotational hinge {
  between base (axisBase,axisDir,hand) and arm (b,d,h);
  minimal -85;
  maximal 85;
  init 10;
}
drive hingeDrive { force hinge; minimalforce 0; maximalforce 800; }
sensor hingeSensor { joint hinge; }
sensor contact { contact arm; }
)";

std::string Error(const std::string& text) {
  try {
    ParseRrb(text, "x.rrb");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RrbRobot, ReadsEveryEntityInDeclarationOrder) {
  const RrbRobot r = ParseRrb(kTwoLinks, "two.rrb");
  ASSERT_EQ(r.materials.size(), 1u);
  EXPECT_EQ(r.materials[0].density, 2.0);
  EXPECT_EQ(r.materials[0].colour, (std::array<double, 3>{1.0, 0.5, 0.0}));
  ASSERT_EQ(r.links.size(), 2u);
  EXPECT_TRUE(r.links[0].torso);
  EXPECT_FALSE(r.links[1].torso);
  EXPECT_EQ(r.links[1].geometry, "arm.wrl");
  ASSERT_EQ(r.links[1].points.size(), 3u);
  EXPECT_EQ(r.links[1].points[2].first, "h");
  EXPECT_EQ(r.links[1].points[2].second, (std::array<double, 3>{1.0, 0.0, -0.25}));
  ASSERT_EQ(r.joints.size(), 1u);
  EXPECT_EQ(r.joints[0].kind, RrbJointKind::kRotational);
  EXPECT_EQ(r.joints[0].a.link, "base");
  EXPECT_EQ(r.joints[0].b.hand, "h");
  EXPECT_EQ(r.joints[0].minimal, -85.0);
  EXPECT_EQ(r.joints[0].init, 10.0);
  ASSERT_EQ(r.drives.size(), 1u);
  EXPECT_EQ(r.drives[0].joint, "hinge");
  EXPECT_EQ(r.drives[0].maximal_force, 800.0);
  ASSERT_EQ(r.sensors.size(), 2u);
  EXPECT_EQ(r.sensors[1].kind, RrbSensorKind::kContact);
  EXPECT_EQ(r.sensors[1].target, "arm");
  // friction and scaleall have no equivalent: listed with their lines
  ASSERT_EQ(r.not_reproduced.size(), 2u);
  EXPECT_NE(r.not_reproduced[0].find("two.rrb:4: material metal: friction not reproduced"), std::string::npos);
  EXPECT_NE(r.not_reproduced[1].find("two.rrb:6: scaleall: not reproduced"), std::string::npos);
}

TEST(RrbRobot, BadRobotsNameTheLineAndTheName) {
  EXPECT_NE(Error("robot x { }").find("x.rrb:1: \"robot\": not a statement of a SIGEL robot"), std::string::npos);
  std::string missing_point = kTwoLinks;
  missing_point.replace(missing_point.find("(b,d,h)"), 7, "(b,d,q)");
  EXPECT_NE(Error(missing_point).find("x.rrb:20: joint hinge: link arm has no point \"q\""), std::string::npos)
      << Error(missing_point);
  std::string two_torsos = kTwoLinks;
  two_torsos.replace(two_torsos.find("  geometry \"arm.wrl\""), 0, "  torso;\n");
  EXPECT_NE(Error(two_torsos).find("link arm: a second torso (the first: base)"), std::string::npos);
  std::string no_material = kTwoLinks;
  no_material.replace(no_material.find("material metal;\n  point b"), 15, "material wood;");
  EXPECT_NE(Error(no_material).find("link arm: no material \"wood\""), std::string::npos) << Error(no_material);
  EXPECT_NE(Error("link a {\n geometry \"a.wrl\"\n}").find("x.rrb:3: expected ';'"), std::string::npos)
      << Error("link a {\n geometry \"a.wrl\"\n}");
  EXPECT_NE(Error("material m { density -1; }").find("density must be positive"), std::string::npos);
  EXPECT_NE(Error("material m { density 1; }").find("the robot has no links"), std::string::npos);
  std::string bad_drive = kTwoLinks;
  bad_drive.replace(bad_drive.find("force hinge"), 11, "force knee");
  EXPECT_NE(Error(bad_drive).find("drive hingeDrive: no joint \"knee\""), std::string::npos);
  // names are unique per kind, points per link, and a sensor senses one thing
  std::string two_arms = kTwoLinks;
  two_arms.replace(two_arms.find("joint rotational"), 0, "link arm { geometry \"arm.wrl\"; material metal; }\n");
  EXPECT_NE(Error(two_arms).find("x.rrb:20: a second link named arm (the first: line 15)"), std::string::npos)
      << Error(two_arms);
  std::string twice = kTwoLinks;
  twice.replace(twice.find("point d=(0,1,0);"), 0, "point b=(1,1,1); ");
  EXPECT_NE(Error(twice).find("link arm: point b is defined twice"), std::string::npos) << Error(twice);
  EXPECT_NE(Error("sensor s { joint j; pitch body; }").find("sensor s: senses joint already"), std::string::npos);
  EXPECT_NE(Error("material m { colour red 2 green 0 blue 0; }").find("colour red 2 is outside [0, 1]"),
            std::string::npos);
  EXPECT_NE(Error("link a {\x01}").find("x.rrb:1: unexpected character \\x01"), std::string::npos);
}

// SIGEL 1.3's own robots (../shared/sigel13; skipped where absent): the counts in
// docs/sigel13.md#the-shipped-robots
TEST(RrbRobot, ReadsTheShippedRobots) {
  const std::filesystem::path dir = std::filesystem::path(SIGEL_SOURCE_DIR) / ".." / "shared" / "sigel13" / "robots";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir << " (SIGEL 1.3's robots)";
  const RrbRobot walker = ReadRrb((dir / "walker" / "walker.rrb").string());
  EXPECT_EQ(walker.links.size(), 19u);
  EXPECT_EQ(walker.joints.size(), 18u);
  EXPECT_EQ(walker.drives.size(), 18u);
  EXPECT_EQ(walker.sensors.size(), 18u);
  for (const RrbDrive& d : walker.drives) EXPECT_EQ(d.maximal_force, 50.0) << d.name;
  const auto torso = std::find_if(walker.links.begin(), walker.links.end(), [](const RrbLink& l) { return l.torso; });
  ASSERT_NE(torso, walker.links.end());
  EXPECT_EQ(torso->name, "body");
  EXPECT_TRUE(walker.not_reproduced.empty());
  const RrbRobot insect = ReadRrb((dir / "insect" / "insect.rrb").string());
  EXPECT_EQ(insect.links.size(), 13u);
  EXPECT_EQ(insect.joints.size(), 12u);
  EXPECT_EQ(insect.drives.size(), 12u);
  EXPECT_EQ(insect.sensors.size(), 12u);
  const RrbRobot hammer = ReadRrb((dir / "hammer" / "hammer.rrb").string());
  EXPECT_EQ(hammer.links.size(), 5u);
  EXPECT_EQ(hammer.joints.size(), 4u);
  EXPECT_EQ(hammer.drives.size(), 4u);
  EXPECT_EQ(hammer.sensors.size(), 0u);
}

}  // namespace
}  // namespace sigel::sigel13
