// Geometry export from the compiled model: every visible geom with its body, type and the
// material's colour where the geom has none, meshes with vertices and faces, the world left out.
#include "sigel/server/scene_export.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sigel/sim/robot.h"
#include "tests/server/server_fixture.h"

namespace sigel::server {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModel = R"(<mujoco>
  <asset>
    <material name="red" rgba="1 0 0 1"/>
    <mesh name="tetra" vertex="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="torso" pos="0 0 0.3">
      <freejoint/>
      <geom type="box" size="0.1 0.05 0.02" material="red"/>
      <geom type="sphere" size="0.03" pos="0.1 0 0" rgba="0 1 0 1" material="red"/>
      <geom type="capsule" size="0.01 0.05" group="3"/>
      <body name="leg" pos="0.1 0 0">
        <joint name="hip" type="hinge" axis="0 1 0" limited="true" range="-45 45"/>
        <geom type="mesh" mesh="tetra"/>
        <geom type="cylinder" size="0.01 0.05" pos="0 0 -0.05"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="hip" gear="1" ctrlrange="-1 1" ctrllimited="true"/></actuator>
</mujoco>)";

class SceneExportTest : public testing::ServerTest {};

TEST_F(SceneExportTest, GeometryOfTheCompiledModel) {
  sim::RobotDef def;
  def.model = Write("scene.xml", kModel);
  def.settle_time = 0.0;
  const sim::Robot robot = sim::Robot::Load(def);
  const nlohmann::json g = SceneGeometry(robot);
  ASSERT_EQ(g["bodies"].size(), 2U);
  EXPECT_EQ(g["bodies"][0]["name"], "torso");
  EXPECT_EQ(g["bodies"][0]["parent"], -1);
  EXPECT_EQ(g["bodies"][1]["parent"], 0);
  // the group-3 capsule is hidden, as MuJoCo hides it by default
  ASSERT_EQ(g["geoms"].size(), 5U);
  EXPECT_EQ(g["geoms"][0]["type"], "plane");
  EXPECT_EQ(g["geoms"][0]["body"], -1);
  EXPECT_EQ(g["geoms"][1]["type"], "box");
  EXPECT_EQ(g["geoms"][1]["rgba"], nlohmann::json::array({1.0, 0.0, 0.0, 1.0}));  // the material's
  EXPECT_EQ(g["geoms"][2]["rgba"], nlohmann::json::array({0.0, 1.0, 0.0, 1.0}));  // its own
  EXPECT_EQ(g["geoms"][2]["pos"][0], 0.1);
  EXPECT_EQ(g["geoms"][3]["type"], "mesh");
  EXPECT_EQ(g["geoms"][3]["mesh"], 0);
  EXPECT_EQ(g["geoms"][3]["body"], 1);
  EXPECT_EQ(g["geoms"][4]["type"], "cylinder");
  ASSERT_EQ(g["meshes"].size(), 1U);
  EXPECT_EQ(g["meshes"][0]["vertices"].size(), 12U);
  const nlohmann::json& faces = g["meshes"][0]["faces"];
  EXPECT_EQ(faces.size() % 3, 0U);
  EXPECT_GE(faces.size(), 12U);  // a tetrahedron's hull: 4 triangles
  for (const auto& i : faces) EXPECT_LT(i.get<int>(), 4);
}

TEST_F(SceneExportTest, ABodyWithoutVisualGeomsIsExportedWithItsCollisionGeoms) {
  // the leg's only geom in group 3: a model shipped without that body's visual mesh
  std::string xml = kModel;
  const std::string cylinder = R"(<geom type="cylinder" size="0.01 0.05" pos="0 0 -0.05"/>)";
  const std::string mesh = R"(<geom type="mesh" mesh="tetra"/>)";
  xml.erase(xml.find(mesh), mesh.size());
  xml.replace(xml.find(cylinder), cylinder.size(), R"(<geom type="cylinder" size="0.01 0.05" group="3"/>)");
  sim::RobotDef def;
  def.model = Write("scene.xml", xml);
  def.settle_time = 0.0;
  const nlohmann::json g = SceneGeometry(sim::Robot::Load(def));
  // floor, box, sphere and the leg's cylinder; the torso's group-3 capsule stays hidden
  ASSERT_EQ(g["geoms"].size(), 4U);
  EXPECT_EQ(g["geoms"][3]["type"], "cylinder");
  EXPECT_EQ(g["geoms"][3]["body"], 1);
}

TEST_F(SceneExportTest, NamesTheTracesColumns) {
  sim::RobotDef def;
  def.model = Write("scene.xml", kModel);
  def.settle_time = 0.0;
  const sim::Robot robot = sim::Robot::Load(def);
  // nothing recorded yet (a recorded episode is tested through the replay endpoint, api_test.cc)
  const sim::Trajectory trajectory(robot, 10.0, true);
  const nlohmann::json empty = SceneFrames(robot, trajectory);
  EXPECT_TRUE(empty["t"].empty());
  EXPECT_TRUE(SceneTrace(robot, trajectory)["t"].empty());
  EXPECT_EQ(SceneTrace(robot, trajectory)["actuator_names"].size(), 1U);
}

}  // namespace
}  // namespace sigel::server
