// SIGEL 1.3's .rrb robots assembled as MJCF (docs/sigel13.md): the y-up to z-up frame, each link a body
// with its mesh and the material's density, the links placed so that every joint's axes coincide
// and its hand directions enclose the initial angle, the hinges' sign, limits and start angle,
// SIGEL's drive and sensor numbering, the free torso lifted onto the floor, no link-link
// collision, the errors naming the file and line, what is listed as not reproduced, and SIGEL's
// own robots standing.
#include "sigel/sigel13/rrb_mjcf.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/sim/robot.h"
#include "sigel/sigel13/rrb_robot.h"
#include "tests/sim/sim_test_util.h"

namespace sigel::sim {

using sigel13::ReadRrb;
using sigel13::ReadRrbAsMjcf;
using sigel13::RrbJoint;
using sigel13::RrbLink;
using sigel13::RrbMjcf;
using sigel13::RrbRobot;
using sigel13::RrbSide;
namespace {

using Vec = std::array<double, 3>;

constexpr double kDeg = std::numbers::pi / 180.0;

// a closed box [lo, hi] as a VRML 2.0 IndexedFaceSet, its faces wound outwards
std::string BoxWrl(const Vec& lo, const Vec& hi) {
  std::string points;
  for (int k = 0; k < 8; ++k) {
    const double x = (k == 1 || k == 2 || k == 5 || k == 6) ? hi[0] : lo[0];
    const double y = (k == 2 || k == 3 || k == 6 || k == 7) ? hi[1] : lo[1];
    const double z = k >= 4 ? hi[2] : lo[2];
    points += fmt::format("{}{} {} {}", k == 0 ? "" : ", ", x, y, z);
  }
  return fmt::format(R"(#VRML V2.0 utf8
Shape {{
  geometry IndexedFaceSet {{
    coord Coordinate {{ point [ {} ] }}
    coordIndex [ 0 3 2 1 -1, 4 5 6 7 -1, 0 1 5 4 -1, 2 3 7 6 -1, 0 4 7 3 -1, 1 2 6 5 -1 ]
  }}
}}
)",
                     points);
}

// the eight corners of a box
std::vector<Vec> Corners(const Vec& lo, const Vec& hi) {
  std::vector<Vec> out;
  for (int k = 0; k < 8; ++k) out.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
  return out;
}

// `text` with the first `from` replaced by `to`
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// the 1-based line of the first occurrence of `what`
int LineOf(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

Vec Sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec Cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec Unit(const Vec& a) {
  const double n = std::sqrt(Dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

// SIGEL's y up -> MuJoCo's z up
Vec ZUp(const Vec& v) { return {v[0], -v[2], v[1]}; }

// a point of a link (SIGEL coordinates) in MuJoCo's world
Vec WorldPoint(const mjModel& m, const mjData& d, const std::string& body, const Vec& p) {
  const int b = mj_name2id(&m, mjOBJ_BODY, body.c_str());
  EXPECT_GT(b, 0) << body;
  const mjtNum* x = d.xpos + 3 * b;
  const mjtNum* r = d.xmat + 9 * b;
  const Vec q = ZUp(p);
  Vec out{};
  for (int i = 0; i < 3; ++i)
    out[static_cast<std::size_t>(i)] = x[i] + r[3 * i] * q[0] + r[3 * i + 1] * q[1] + r[3 * i + 2] * q[2];
  return out;
}

// a direction of a link (SIGEL coordinates) in MuJoCo's world
Vec WorldDirection(const mjModel& m, const mjData& d, const std::string& body, const Vec& v) {
  return Sub(WorldPoint(m, d, body, v), WorldPoint(m, d, body, {0, 0, 0}));
}

Vec PointOf(const RrbRobot& r, const std::string& link, const std::string& point) {
  for (const RrbLink& l : r.links) {
    if (l.name != link) continue;
    for (const auto& [name, p] : l.points) {
      if (name == point) return p;
    }
  }
  ADD_FAILURE() << "no point " << point << " of " << link;
  return {};
}

// a joint side in the world: its base point, unit axis and unit hand direction (perpendicular)
struct WorldSide {
  Vec base, axis, hand;
};

WorldSide SideInWorld(const mjModel& m, const mjData& d, const RrbRobot& r, const RrbSide& s) {
  WorldSide w;
  const Vec base = PointOf(r, s.link, s.base);
  w.base = WorldPoint(m, d, s.link, base);
  w.axis = Unit(WorldDirection(m, d, s.link, Sub(PointOf(r, s.link, s.dir), base)));
  const Vec h = WorldDirection(m, d, s.link, Sub(PointOf(r, s.link, s.hand), base));
  const double along = Dot(h, w.axis);
  w.hand = Unit({h[0] - along * w.axis[0], h[1] - along * w.axis[1], h[2] - along * w.axis[2]});
  return w;
}

// the angle that turns `from` into `to` about `axis`, radians
double SignedAngle(const Vec& from, const Vec& to, const Vec& axis) {
  return std::atan2(Dot(axis, Cross(from, to)), Dot(from, to));
}

// the boxes of the robot below, SIGEL coordinates
const Vec kBaseLo = {-1, -0.25, -0.5}, kBaseHi = {1, 0.25, 0.5};
const Vec kArmLo = {0, -0.1, -0.1}, kArmHi = {1, 0.1, 0.1};
const Vec kLegLo = {-0.1, -0.1, -1}, kLegHi = {0.1, 0.1, 0};

// four links, the joints on skew axes with hand points off the perpendicular; the knee and the
// tail have their torso-side link as side B; drives and sensors in orders of their own
constexpr const char* kFourLinks = R"(material heavy { density 2; colour red 1 green 0 blue 0; }
material light { density 0.5; colour red 0 green 0.5 blue 1; }
link arm {
  geometry "arm.wrl";
  material light;
  point b=(0.1,0,0); point d=(0.1,1,0); point h=(0.5,0.3,0.2);
  point kb=(0.9,0,0); point kd=(0.9,0,0.5); point kh=(0.9,-2,0.1);
}
link base {
  torso;
  geometry "base.wrl";
  material heavy;
  point hb=(0.8,0,0.3); point hd=(0.8,0.2,1.3); point hh=(1.8,0.5,0.3);
  point tb=(-0.8,0,0); point td=(-0.8,0,1); point th=(-0.8,1,0);
}
link leg {
  geometry "leg.wrl";
  material light;
  point b=(0,0,0); point d=(0,0,-1); point h=(0.3,0.1,0);
}
link tail {
  geometry "arm.wrl";
  material light;
  point b=(0.05,0,0); point d=(0.05,-1,0); point h=(0.05,0,1);
}
joint rotational hip {
  between base (hb,hd,hh) and arm (b,d,h);
  minimal -20; maximal 60; init 30;
}
joint rotational knee {
  between leg (b,d,h) and arm (kb,kd,kh);
  minimal -90; maximal 10; init -40;
}
joint rotational tail {
  between tail (b,d,h) and base (tb,td,th);
  minimal 0; maximal 0; init 15;
}
drive tailDrive { force tail; minimalforce 0; maximalforce 30; }
drive hipDrive { force hip; minimalforce 0; maximalforce 10; }
drive kneeDrive { force knee; minimalforce 0; maximalforce 20; }
sensor kneeSensor { joint knee; }
sensor basePitch { pitch base; }
sensor legContact { contact leg; }
sensor armRoll { roll arm; }
sensor hipSensor { joint hip; }
)";

class RrbMjcfTest : public testing::SimTest {
 protected:
  void SetUp() override {
    SimTest::SetUp();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           fmt::format("sigel_rrb_mjcf_{}_{:08x}", info->name(), std::random_device{}());
    std::filesystem::create_directories(dir_);
    Write("base.wrl", BoxWrl(kBaseLo, kBaseHi));
    Write("arm.wrl", BoxWrl(kArmLo, kArmHi));
    Write("leg.wrl", BoxWrl(kLegLo, kLegHi));
    Write("cube.wrl", BoxWrl({0, 0, 0}, {1, 1, 1}));
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    SimTest::TearDown();
  }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  Robot Load(const std::string& rrb, double settle_time = 0.0) const {
    RobotDef def;
    def.model = rrb;
    def.settle_time = settle_time;
    return Robot::Load(def);
  }

  // the InputError of converting `text` as bad.rrb, or "" if it converts
  std::string Error(const std::string& text) const {
    try {
      ReadRrbAsMjcf(Write("bad.rrb", text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  std::string Bad(int line) const { return fmt::format("{}:{}: ", (dir_ / "bad.rrb").string(), line); }

  std::filesystem::path dir_;
};

// a link is a body of its name whose mesh has the material's density and colour; MuJoCo
// integrates the closed mesh exactly (exactmeshinertia), so a unit cube of density 2 weighs 2
TEST_F(RrbMjcfTest, EachLinkIsABodyWithItsMeshMaterialDensityAndColour) {
  const std::string rrb = Write("cubes.rrb", R"(material a { density 2; colour red 1 green 0.5 blue 0; }
material b { density 3; colour red 0 green 0 blue 1; }
link one { torso; geometry "cube.wrl"; material a; point o=(0,0,0); point z=(0,0,1); point x=(1,0,0); }
link two { geometry "cube.wrl"; material b; point o=(0,0,0); point z=(0,0,1); point x=(1,0,0); }
joint rotational j { between one (o,z,x) and two (o,z,x); minimal -10; maximal 10; init 0; }
drive d { force j; minimalforce 0; maximalforce 1; }
)");
  const Robot robot = Load(rrb);
  const mjModel& m = robot.model();
  ASSERT_EQ(m.nbody, 3);  // the world and the two links
  const int one = mj_name2id(&m, mjOBJ_BODY, "one"), two = mj_name2id(&m, mjOBJ_BODY, "two");
  ASSERT_GT(one, 0);
  ASSERT_GT(two, 0);
  EXPECT_NEAR(m.body_mass[one], 2.0, 1e-9);
  EXPECT_NEAR(m.body_mass[two], 3.0, 1e-9);
  EXPECT_NEAR(robot.mass(), 5.0, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.body_inertia[3 * one + i], 2.0 / 6.0, 1e-9);  // m s^2 / 6
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_bodyid[g] == 0) continue;
    EXPECT_EQ(m.geom_type[g], mjGEOM_MESH);
    const std::array<float, 4> rgba = {m.geom_rgba[4 * g], m.geom_rgba[4 * g + 1], m.geom_rgba[4 * g + 2],
                                       m.geom_rgba[4 * g + 3]};
    EXPECT_EQ(rgba, (m.geom_bodyid[g] == one ? std::array<float, 4>{1, 0.5f, 0, 1} : std::array<float, 4>{0, 0, 1, 1}));
  }
  // the mesh travels inline: the MJCF names no mesh file
  const RrbMjcf converted = ReadRrbAsMjcf(rrb);
  EXPECT_NE(converted.xml.find("vertex=\""), std::string::npos);
  EXPECT_EQ(converted.xml.find(".wrl\""), std::string::npos);
}

// SIGEL's y up is MuJoCo's z up: a box tall in SIGEL's y stands tall in MuJoCo's z
TEST_F(RrbMjcfTest, SigelsYUpBecomesMujocosZUp) {
  Write("tall.wrl", BoxWrl({0, 0, 0}, {0.2, 3, 0.5}));
  const std::string rrb = Write("tall.rrb", R"(material a { density 1; }
link tall { torso; geometry "tall.wrl"; material a; point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); }
link small { geometry "cube.wrl"; material a; point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); }
joint rotational j { between tall (o,y,x) and small (o,y,x); minimal 0; maximal 0; init 0; }
drive d { force j; minimalforce 0; maximalforce 1; }
)");
  const Robot robot = Load(rrb);
  const mjModel& m = robot.model();
  const DataPtr d = MakeData(m);
  mj_forward(&m, d.get());
  // the torso is unrotated, and its box spans x [0, 0.2], y [-0.5, 0] and z [0, 3] (lifted by 0)
  const int tall = mj_name2id(&m, mjOBJ_BODY, "tall");
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(d->xmat[9 * tall + i], i % 4 == 0 ? 1.0 : 0.0, 1e-9) << i;
  Vec lo = {1e9, 1e9, 1e9}, hi = {-1e9, -1e9, -1e9};
  for (const Vec& c : Corners({0, 0, 0}, {0.2, 3, 0.5})) {
    const Vec w = WorldPoint(m, *d, "tall", c);
    for (std::size_t i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], w[i]);
      hi[i] = std::max(hi[i], w[i]);
    }
  }
  EXPECT_NEAR(lo[0], 0.0, 1e-9);
  EXPECT_NEAR(hi[0], 0.2, 1e-9);
  EXPECT_NEAR(lo[1], -0.5, 1e-9);
  EXPECT_NEAR(hi[1], 0.0, 1e-9);
  EXPECT_NEAR(lo[2], 0.0, 1e-9);
  EXPECT_NEAR(hi[2], 3.0, 1e-9);
  // SIGEL's y axis (the joint's) is MuJoCo's z
  const int j = mj_name2id(&m, mjOBJ_JOINT, "j");
  EXPECT_NEAR(std::abs(m.jnt_axis[3 * j + 2]), 1.0, 1e-9);
}

// a translational joint as a hinge: B's base sits -init along A's axis (a hinge turns B's hand by
// -init), and the slide's coordinate is that offset, so it runs opposite to the .rrb's lengths
// (q = -length) over the whole range
TEST_F(RrbMjcfTest, SlidesRunOppositeToTheRrbLengths) {
  const std::string rrb = Write("slide.rrb", R"(material a { density 1; }
link base { torso; geometry "cube.wrl"; material a; point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); }
link top { geometry "cube.wrl"; material a; point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); }
joint translational s { between base (o,y,x) and top (o,y,x); minimal 0; maximal 1; init 0.3; }
drive d { force s; minimalforce 0; maximalforce 1; }
)");
  const Robot robot = Load(rrb);
  const mjModel& m = robot.model();
  const int s = mj_name2id(&m, mjOBJ_JOINT, "s");
  ASSERT_GE(s, 0);
  EXPECT_EQ(m.jnt_type[s], mjJNT_SLIDE);
  EXPECT_NEAR(m.jnt_range[2 * s], -1.0, 1e-12);
  EXPECT_NEAR(m.jnt_range[2 * s + 1], 0.0, 1e-12);
  const DataPtr d = MakeData(m);
  for (const double q : {-0.3, 0.0, -1.0}) {
    mj_resetData(&m, d.get());
    d->qpos[m.jnt_qposadr[s]] = q;
    mj_forward(&m, d.get());
    // SIGEL's y (the axis) is MuJoCo's z: the offset of top's base above base's
    const Vec offset = Sub(WorldPoint(m, *d, "top", {0, 0, 0}), WorldPoint(m, *d, "base", {0, 0, 0}));
    EXPECT_NEAR(offset[2], q, 1e-9) << "q = " << q;
    EXPECT_NEAR(offset[0], 0.0, 1e-9);
    EXPECT_NEAR(offset[1], 0.0, 1e-9);
  }
}

// every joint's base points coincide, its axes are parallel and B's hand direction is A's turned
// by -init about the axis, whichever side the torso is on; moved, the hinge's angle turns A's hand
// into B's, so the angle runs opposite to the .rrb's degrees
TEST_F(RrbMjcfTest, JointsAssembleAtTheirInitialAngleAndTurnAboutTheirAxes) {
  const std::string rrb = Write("four.rrb", kFourLinks);
  const RrbRobot r = ReadRrb(rrb);
  const Robot robot = Load(rrb);
  const mjModel& m = robot.model();
  const DataPtr d = MakeData(m);
  mj_forward(&m, d.get());
  for (const RrbJoint& j : r.joints) {
    const WorldSide a = SideInWorld(m, *d, r, j.a), b = SideInWorld(m, *d, r, j.b);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(a.base[i], b.base[i], 1e-7) << j.name;
    EXPECT_NEAR(Dot(a.axis, b.axis), 1.0, 1e-9) << j.name;
    EXPECT_NEAR(std::acos(std::clamp(Dot(a.hand, b.hand), -1.0, 1.0)), std::abs(j.init) * kDeg, 1e-7) << j.name;
    EXPECT_NEAR(SignedAngle(a.hand, b.hand, a.axis), -j.init * kDeg, 1e-7) << j.name;
  }
  // each hinge moved by its own amount: the base points stay together, and the angle from A's
  // hand to B's is the hinge's coordinate
  const std::vector<double> moves = {0.3, -0.5, 1.1};
  for (std::size_t k = 0; k < r.joints.size(); ++k) {
    const int jid = mj_name2id(&m, mjOBJ_JOINT, r.joints[k].name.c_str());
    ASSERT_GE(jid, 0);
    d->qpos[m.jnt_qposadr[jid]] += moves[k];
  }
  mj_forward(&m, d.get());
  for (const RrbJoint& j : r.joints) {
    const int jid = mj_name2id(&m, mjOBJ_JOINT, j.name.c_str());
    const WorldSide a = SideInWorld(m, *d, r, j.a), b = SideInWorld(m, *d, r, j.b);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(a.base[i], b.base[i], 1e-7) << j.name;
    EXPECT_NEAR(Dot(a.axis, b.axis), 1.0, 1e-9) << j.name;
    EXPECT_NEAR(SignedAngle(a.hand, b.hand, a.axis), d->qpos[m.jnt_qposadr[jid]], 1e-7) << j.name;
  }
}

// hinges start at -init radians (ref = -init), limited to [-maximal, -minimal]; equal minimal and
// maximal leave a joint unlimited, and a joint sensor spans the hinge's range
TEST_F(RrbMjcfTest, HingesRunOppositeToTheRrbDegreesWithTheirLimits) {
  const Robot robot = Load(Write("four.rrb", kFourLinks));
  const mjModel& m = robot.model();
  const int hip = mj_name2id(&m, mjOBJ_JOINT, "hip"), knee = mj_name2id(&m, mjOBJ_JOINT, "knee"),
            tail = mj_name2id(&m, mjOBJ_JOINT, "tail");
  ASSERT_GE(hip, 0);
  ASSERT_GE(knee, 0);
  ASSERT_GE(tail, 0);
  for (int j : {hip, knee, tail}) EXPECT_EQ(m.jnt_type[j], mjJNT_HINGE);
  EXPECT_EQ(m.jnt_limited[hip], 1);
  EXPECT_NEAR(m.jnt_range[2 * hip], -60 * kDeg, 1e-8);
  EXPECT_NEAR(m.jnt_range[2 * hip + 1], 20 * kDeg, 1e-8);
  EXPECT_NEAR(m.qpos0[m.jnt_qposadr[hip]], -30 * kDeg, 1e-8);
  EXPECT_EQ(m.jnt_limited[knee], 1);
  EXPECT_NEAR(m.jnt_range[2 * knee], -10 * kDeg, 1e-8);
  EXPECT_NEAR(m.jnt_range[2 * knee + 1], 90 * kDeg, 1e-8);
  EXPECT_NEAR(m.qpos0[m.jnt_qposadr[knee]], 40 * kDeg, 1e-8);
  EXPECT_EQ(m.jnt_limited[tail], 0);
  EXPECT_NEAR(m.qpos0[m.jnt_qposadr[tail]], -15 * kDeg, 1e-8);
  // the knee's sensor (channel 0) reads over the knee's range
  ASSERT_FALSE(robot.channels().empty());
  EXPECT_NEAR(robot.channels()[0].lo, -10 * kDeg, 1e-8);
  EXPECT_NEAR(robot.channels()[0].hi, 90 * kDeg, 1e-8);
}

// MOVE's numbering is the drives' declaration order (a motor per drive, gear = maximalforce,
// control in [-1, 1]); SENSE's is the sensors', whatever the joints' order
TEST_F(RrbMjcfTest, ActuatorsFollowTheDrivesAndChannelsTheSensorsInDeclarationOrder) {
  const Robot robot = Load(Write("four.rrb", kFourLinks));
  const mjModel& m = robot.model();
  ASSERT_EQ(m.nu, 3);
  const std::array<const char*, 3> drives = {"tailDrive", "hipDrive", "kneeDrive"};
  const std::array<const char*, 3> joints = {"tail", "hip", "knee"};
  const std::array<double, 3> gears = {30, 10, 20};
  for (int a = 0; a < 3; ++a) {
    const auto i = static_cast<std::size_t>(a);
    EXPECT_EQ(robot.actuators()[i].name, drives[i]);
    EXPECT_EQ(robot.actuators()[i].kind, ActuatorKind::kForce);
    EXPECT_EQ(robot.actuators()[i].joint, mj_name2id(&m, mjOBJ_JOINT, joints[i])) << drives[i];
    EXPECT_EQ(m.actuator_gear[6 * a], gears[i]) << drives[i];
    EXPECT_EQ(m.actuator_ctrllimited[a], 1);
    EXPECT_EQ(m.actuator_ctrlrange[2 * a], -1.0);
    EXPECT_EQ(m.actuator_ctrlrange[2 * a + 1], 1.0);
  }
  ASSERT_EQ(robot.channels().size(), 5u);
  struct Expected {
    const char* name;
    ChannelKind kind;
    int id;
  };
  const Expected expected[] = {
      {"knee", ChannelKind::kJointAngle, mj_name2id(&m, mjOBJ_JOINT, "knee")},
      {"base_pitch", ChannelKind::kTorsoPitch, mj_name2id(&m, mjOBJ_BODY, "base")},
      {"leg_contact", ChannelKind::kContact, mj_name2id(&m, mjOBJ_BODY, "leg")},
      {"arm_roll", ChannelKind::kTorsoRoll, mj_name2id(&m, mjOBJ_BODY, "arm")},
      {"hip", ChannelKind::kJointAngle, mj_name2id(&m, mjOBJ_JOINT, "hip")},
  };
  for (std::size_t i = 0; i < 5; ++i) {
    const SensorChannel& c = robot.channels()[i];
    EXPECT_EQ(c.name, expected[i].name) << i;
    EXPECT_EQ(c.kind, expected[i].kind) << i;
    EXPECT_EQ(c.id, expected[i].id) << i;
  }
}

// the torso, declared second, is the free root body ("sigel_base"), and the robot stands on z = 0: its
// lowest vertex at qpos0 touches the floor
TEST_F(RrbMjcfTest, TheTorsoIsFreeAndTheRobotIsLiftedOntoTheFloor) {
  const Robot robot = Load(Write("four.rrb", kFourLinks));
  const mjModel& m = robot.model();
  EXPECT_EQ(m.nbody - 1, 4);
  const int base = mj_name2id(&m, mjOBJ_BODY, "base");
  ASSERT_GT(base, 0);
  EXPECT_EQ(robot.torso(), base);
  EXPECT_EQ(m.body_parentid[base], 0);
  const int root = mj_name2id(&m, mjOBJ_JOINT, "sigel_base");
  ASSERT_GE(root, 0);
  EXPECT_EQ(m.jnt_type[root], mjJNT_FREE);
  EXPECT_EQ(m.jnt_bodyid[root], base);
  for (const char* link : {"arm", "leg", "tail"}) {
    const int b = mj_name2id(&m, mjOBJ_BODY, link);
    ASSERT_GT(b, 0) << link;
    EXPECT_NE(m.body_parentid[b], 0) << link;  // hangs from the torso, not the world
  }
  const DataPtr d = MakeData(m);
  mj_forward(&m, d.get());
  double lowest = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::string, std::vector<Vec>>> boxes = {{"base", Corners(kBaseLo, kBaseHi)},
                                                                       {"arm", Corners(kArmLo, kArmHi)},
                                                                       {"tail", Corners(kArmLo, kArmHi)},
                                                                       {"leg", Corners(kLegLo, kLegHi)}};
  for (const auto& [link, corners] : boxes) {
    for (const Vec& c : corners) lowest = std::min(lowest, WorldPoint(m, *d, link, c)[2]);
  }
  EXPECT_NEAR(lowest, 0.0, 1e-6);
}

// SIGEL has no link-link collision: the links touch only the floor plane, even where two of them
// overlap (siblings, which MuJoCo's parent-child filter would not exclude)
TEST_F(RrbMjcfTest, LinksCollideWithTheFloorOnly) {
  const Robot robot = Load(Write("twins.rrb", R"(material a { density 1; }
link base { torso; geometry "cube.wrl"; material a; point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); }
link left { geometry "cube.wrl"; material a; point o=(0.5,0.5,0.5); point y=(0.5,1.5,0.5); point x=(1.5,0.5,0.5); }
link right { geometry "cube.wrl"; material a; point o=(0.5,0.5,0.5); point y=(0.5,1.5,0.5); point x=(1.5,0.5,0.5); }
joint rotational l { between base (o,y,x) and left (o,y,x); init 0; }
joint rotational r { between base (o,y,x) and right (o,y,x); init 10; }
drive d { force l; minimalforce 0; maximalforce 1; }
)"));
  const mjModel& m = robot.model();
  const int floor = mj_name2id(&m, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  EXPECT_EQ(m.geom_type[floor], mjGEOM_PLANE);
  EXPECT_EQ(m.geom_bodyid[floor], 0);
  EXPECT_EQ(m.geom_contype[floor], 1);
  EXPECT_EQ(m.geom_conaffinity[floor], 1);
  int robot_geoms = 0;
  for (int g = 0; g < m.ngeom; ++g) {
    if (g == floor) continue;
    ++robot_geoms;
    EXPECT_GT(m.geom_bodyid[g], 0) << g;
    EXPECT_EQ(m.geom_contype[g], 2) << g;
    EXPECT_EQ(m.geom_conaffinity[g], 1) << g;
  }
  EXPECT_EQ(robot_geoms, 3);
  // left and right, both children of the base, share half their volume: no contact pairs them
  const DataPtr d = MakeData(m);
  mj_forward(&m, d.get());
  for (int k = 0; k < d->ncon; ++k) {
    EXPECT_TRUE(d->contact[k].geom1 == floor || d->contact[k].geom2 == floor)
        << d->contact[k].geom1 << " with " << d->contact[k].geom2;
  }
  // sunk 0.1 m into the floor, the links touch it
  d->qpos[m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "sigel_base")] + 2] -= 0.1;
  mj_forward(&m, d.get());
  EXPECT_GT(d->ncon, 0);
  for (int k = 0; k < d->ncon; ++k) {
    EXPECT_TRUE(d->contact[k].geom1 == floor || d->contact[k].geom2 == floor)
        << d->contact[k].geom1 << " with " << d->contact[k].geom2;
  }
}

// a robot SIGEL cannot assemble is an InputError naming the .rrb and the statement's line
TEST_F(RrbMjcfTest, RobotsThatCannotBeAssembledNameTheFileAndLine) {
  const std::string ok = R"(material a { density 1; }
link base {
  torso; geometry "cube.wrl"; material a;
  point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); point o2=(0,0,0);
}
link arm {
  geometry "cube.wrl";
  material a;
  point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); point far=(0,2,0);
}
joint rotational j { between base (o,y,x) and arm (o,y,x); minimal 0; maximal 0; init 0; }
drive d { force j; minimalforce 0; maximalforce 1; }
)";
  ASSERT_EQ(Error(ok), "");

  const std::string loose = ok + "link loose {\n  geometry \"cube.wrl\"; material a;\n}\n";
  EXPECT_NE(Error(loose).find(Bad(LineOf(loose, "link loose")) + "link loose: no joint connects it to the torso"),
            std::string::npos)
      << Error(loose);

  const std::string twice = ok + "joint rotational again { between base (o,y,x) and arm (o,y,x); init 0; }\n";
  EXPECT_NE(Error(twice).find(Bad(LineOf(twice, "joint rotational again")) +
                              "joint again: link arm is already joined to the torso"),
            std::string::npos)
      << Error(twice);

  // side A's base and dir points coincide
  const std::string no_axis = Replaced(ok, "base (o,y,x)", "base (o,o2,x)");
  EXPECT_NE(Error(no_axis).find(Bad(LineOf(no_axis, "joint rotational j")) + "joint j: points o and o2 of link base"),
            std::string::npos)
      << Error(no_axis);
  EXPECT_NE(Error(no_axis).find("coincide"), std::string::npos) << Error(no_axis);

  // side B's hand point lies on the axis
  const std::string hand_on_axis = Replaced(ok, "arm (o,y,x)", "arm (o,y,far)");
  EXPECT_NE(
      Error(hand_on_axis).find(Bad(LineOf(hand_on_axis, "joint rotational j")) + "joint j: point far of link arm"),
      std::string::npos)
      << Error(hand_on_axis);
  EXPECT_NE(Error(hand_on_axis).find("lies on the joint's axis"), std::string::npos) << Error(hand_on_axis);

  const std::string no_mesh =
      Replaced(ok, "geometry \"cube.wrl\";\n  material a;", "geometry \"gone.wrl\";\n  material a;");
  EXPECT_NE(Error(no_mesh).find(Bad(LineOf(no_mesh, "link arm")) + "link arm: no mesh file"), std::string::npos)
      << Error(no_mesh);
  EXPECT_NE(Error(no_mesh).find("gone.wrl"), std::string::npos) << Error(no_mesh);
}

// what the reader cannot reproduce (scaleall) carries over, first; the assembly adds a drive's
// minimalforce and an init outside the joint's range
TEST_F(RrbMjcfTest, WhatIsNotReproducedIsListedWithItsLine) {
  const std::string text = R"(material a { density 1; }
scaleall 2;
link base { torso; geometry "cube.wrl"; material a; point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); }
link arm { geometry "cube.wrl"; material a; point o=(0,0,0); point y=(0,1,0); point x=(1,0,0); }
joint rotational j { between base (o,y,x) and arm (o,y,x); minimal -90; maximal -50; init -45; }
drive d { force j; minimalforce 5; maximalforce 10; }
)";
  const std::string rrb = Write("notes.rrb", text);
  const Robot robot = Load(rrb);
  const std::vector<std::string>& notes = robot.not_reproduced();
  ASSERT_EQ(notes.size(), 3u) << fmt::format("{}", fmt::join(notes, "\n"));
  EXPECT_NE(notes[0].find(fmt::format("notes.rrb:{}: scaleall", LineOf(text, "scaleall"))), std::string::npos)
      << notes[0];
  const auto listed = [&notes](const std::string& what) {
    return std::any_of(notes.begin(), notes.end(),
                       [&](const std::string& n) { return n.find(what) != std::string::npos; });
  };
  EXPECT_TRUE(listed(fmt::format("notes.rrb:{}: drive d: minimalforce 5 not reproduced", LineOf(text, "drive d"))))
      << fmt::format("{}", fmt::join(notes, "\n"));
  EXPECT_TRUE(listed(
      fmt::format("notes.rrb:{}: joint j: init -45 lies outside [-90, -50]", LineOf(text, "joint rotational j"))))
      << fmt::format("{}", fmt::join(notes, "\n"));
  // the same list from the converter itself
  EXPECT_EQ(ReadRrbAsMjcf(rrb).not_reproduced, notes);
}

// SIGEL 1.3's own robots (../shared/sigel13; skipped where absent) convert with a body per link,
// a motor per drive and a channel per sensor, in SIGEL's numbering; the walker and the insect stand
TEST_F(RrbMjcfTest, TheShippedRobotsConvertAndTheWalkersStand) {
  const std::filesystem::path dir = std::filesystem::path(SIGEL_SOURCE_DIR) / ".." / "shared" / "sigel13" / "robots";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir << " (SIGEL 1.3's robots)";
  struct Case {
    const char* name;
    int links, drives, sensors;
    bool stands;
  };
  for (const Case& c :
       {Case{"walker", 19, 18, 18, true}, Case{"insect", 13, 12, 12, true}, Case{"hammer", 5, 4, 0, false}}) {
    SCOPED_TRACE(c.name);
    const std::string path = (dir / c.name / (std::string(c.name) + ".rrb")).string();
    const RrbRobot r = ReadRrb(path);
    const Robot robot = Load(path, c.stands ? RobotDef{}.settle_time : 0.0);
    const mjModel& m = robot.model();
    EXPECT_EQ(m.nbody - 1, c.links);
    ASSERT_EQ(m.nu, c.drives);
    ASSERT_EQ(static_cast<int>(robot.channels().size()), c.sensors);
    for (std::size_t a = 0; a < r.drives.size(); ++a) {
      EXPECT_EQ(robot.actuators()[a].name, r.drives[a].name);
      EXPECT_EQ(robot.actuators()[a].joint, mj_name2id(&m, mjOBJ_JOINT, r.drives[a].joint.c_str()));
    }
    for (std::size_t s = 0; s < r.sensors.size(); ++s) EXPECT_EQ(robot.channels()[s].name, r.sensors[s].target);
    const auto torso = std::find_if(r.links.begin(), r.links.end(), [](const RrbLink& l) { return l.torso; });
    ASSERT_NE(torso, r.links.end());
    EXPECT_EQ(robot.torso(), mj_name2id(&m, mjOBJ_BODY, torso->name.c_str()));
    if (c.stands) {
      EXPECT_TRUE(robot.settle().at_rest) << DescribeSettle(robot.settle());
      EXPECT_GT(robot.settle().torso_height, 0.8) << DescribeSettle(robot.settle());
    }
  }
}

}  // namespace
}  // namespace sigel::sim
