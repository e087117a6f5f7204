#include "src/model/model_check.h"

#include <sys/stat.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/sim/mujoco_errors.h"
#include "sigel/sim/robot.h"
#include "tests/sim/sim_test_util.h"

namespace sigel::sim {

using model::CheckModelNumbers;
namespace {

namespace fs = std::filesystem;

using testing::DataPath;
using testing::LoadInline;
using testing::SimTest;

// the error Robot::Load gives, or "" if it loads
std::string LoadError(const std::string& path) {
  RobotDef def;
  def.model = path;
  def.settle_time = 0.0;
  try {
    Robot::Load(def);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// a one-legged robot with `extra` attributes on the option, the leg's geom and its motor
std::string Leg(const std::string& option, const std::string& geom, const std::string& motor,
                const std::string& more = "") {
  return R"(<mujoco><option )" + option + R"(/><worldbody><geom type="plane" size="5 5 0.1"/>
  <body name="torso" pos="0 0 0.5"><freejoint/><geom type="box" size="0.2 0.1 0.05"/>
    <body name="leg" pos="0.2 0 0"><joint name="hip" axis="0 1 0" limited="true" range="-1 1"/>
      <geom name="shin" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.03" )" +
         geom + R"(/></body></body></worldbody>
  <actuator><motor name="drive" joint="hip" )" +
         motor + R"(/></actuator>)" + more + "</mujoco>";
}

// MuJoCo 2.2.2 itself, on the numbers sigel refuses: it takes a nan mass or position as unset,
// and compiles nan or inf gravity, gears, ranges and keyframes as they are
TEST_F(SimTest, MujocoTakesANanMassOrPositionAsUnsetAndCompilesTheRest) {
  const ModelPtr plain = LoadInline(Leg("", "", ""));
  const ModelPtr nan_mass = LoadInline(Leg("", "mass=\"nan\"", ""));
  ASSERT_TRUE(plain && nan_mass);
  EXPECT_EQ(nan_mass->body_mass[2], plain->body_mass[2]);  // the density's mass, without a word
  std::string with_nan_pos = Leg("", "", "");
  const std::string torso_pos = "pos=\"0 0 0.5\"";
  with_nan_pos.replace(with_nan_pos.find(torso_pos), torso_pos.size(), "pos=\"nan 0 0.5\"");
  const ModelPtr nan_pos = LoadInline(with_nan_pos);
  ASSERT_TRUE(nan_pos);
  EXPECT_EQ(nan_pos->body_pos[3 + 2], 0.0);  // not 0.5: the whole position is dropped
  const ModelPtr nan_gravity =
      LoadInline(Leg("gravity=\"0 0 nan\"", "", "gear=\"nan\" ctrllimited=\"true\" ctrlrange=\"-inf inf\""));
  ASSERT_TRUE(nan_gravity);
  EXPECT_TRUE(std::isnan(nan_gravity->opt.gravity[2]));
  EXPECT_TRUE(std::isnan(nan_gravity->actuator_gear[0]));
  EXPECT_TRUE(std::isinf(nan_gravity->actuator_ctrlrange[1]));
  TakeMujocoWarning();  // "XML contains a 'NaN'", which is all MuJoCo says
}

TEST_F(SimTest, TheCompiledModelsNumbersMustBeFinite) {
  struct Case {
    std::string option, geom, motor, more, message;
  };
  for (const Case& c : {
           Case{"gravity=\"0 0 nan\"", "", "", "", "m.xml: option: gravity is \"0 0 nan\""},
           Case{"", "", "gear=\"nan\"", "", "m.xml: actuator \"drive\": gear is \"nan 0 0 0 0 0\""},
           Case{"", "", "ctrllimited=\"true\" ctrlrange=\"-inf inf\"", "",
                "actuator \"drive\": ctrlrange is \"-inf inf\""},
           Case{"", "", "forcelimited=\"true\" forcerange=\"nan 1\"", "", "actuator \"drive\": forcerange is"},
           Case{"", "friction=\"nan 0.005 0.0001\"", "", "", "geom \"shin\": friction is \"nan 0.005 0.0001\""},
           Case{"", "", "", "<keyframe><key name=\"home\" qpos=\"0 0 nan 1 0 0 0 0\"/></keyframe>",
                "key \"home\": qpos is \"0 0 nan 1 0 0 0 0\""},
       }) {
    const ModelPtr m = LoadInline(Leg(c.option, c.geom, c.motor, c.more));
    ASSERT_TRUE(m) << c.message;
    TakeMujocoWarning();  // "XML contains a 'NaN'"
    try {
      CheckModelNumbers(*m, "m.xml");
      ADD_FAILURE() << c.message << ": passed";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a finite number: the model cannot be simulated"), std::string::npos);
    }
  }
  const ModelPtr fine = LoadInline(Leg("", "", ""));
  EXPECT_NO_THROW(CheckModelNumbers(*fine, "m.xml"));
}

struct Unsimulable {
  const char* file;
  const char* message;  // after "PATH"
};

void PrintTo(const Unsimulable& u, std::ostream* os) { *os << u.file; }

class UnsimulableModels : public SimTest, public ::testing::WithParamInterface<Unsimulable> {};

// each file under tests/data/bad/ (also cases of the bad-input catalogue) is refused at load
TEST_P(UnsimulableModels, AreRefusedNamingTheElementAndAttribute) {
  const std::string path = DataPath(std::string("bad/") + GetParam().file);
  const std::string error = LoadError(path);
  EXPECT_EQ(error.rfind(path + GetParam().message, 0), 0u) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

INSTANTIATE_TEST_SUITE_P(
    Files, UnsimulableModels,
    ::testing::Values(
        Unsimulable{"unsimulable_gravity_nan.xml", ":3: option: gravity is \"0 0 nan\", not a finite number"},
        Unsimulable{"unsimulable_gear_nan.xml", ":10: motor \"drive\": gear is nan, not a finite number"},
        Unsimulable{"unsimulable_mass_nan.xml",
                    ":8: geom \"shin\": mass is nan, not a finite number (MuJoCo 2.2.2 would silently give the geom a "
                    "mass from its density instead)"},
        Unsimulable{"unsimulable_mass_inf.xml", ":7: inertial in body \"leg\": mass is inf"},
        Unsimulable{"unsimulable_ctrlrange_inf.xml", ":10: motor \"drive\": ctrlrange is \"-inf inf\""},
        Unsimulable{"unsimulable_forcerange_nan.xml", ":10: motor \"drive\": forcerange is \"nan 1\""},
        Unsimulable{"unsimulable_range_nan.xml", ":7: joint \"hip\": range is \"nan 1\""},
        Unsimulable{"unsimulable_ref_nan.xml", ":7: joint \"hip\": ref is nan"},
        Unsimulable{"unsimulable_pos_nan.xml",
                    ":6: body \"torso\": pos is \"nan 0 0.5\", not a finite number (MuJoCo 2.2.2 would silently take "
                    "it as unset)"},
        Unsimulable{"unsimulable_geom_pos_nan.xml", ":8: geom \"shin\": pos is \"nan 0 0\""},
        Unsimulable{"unsimulable_keyframe_nan.xml", ":11: key \"home\": qpos is \"0 0 nan 1 0 0 0 0\""},
        Unsimulable{"unsimulable_include_device.xml",
                    ":11: /dev/zero: is not a regular file (a device, FIFO or socket), not an included model file"},
        Unsimulable{"unsimulable_mesh_device.xml",
                    ":11: /dev/zero: is not a regular file (a device, FIFO or socket), not a mesh file"},
        Unsimulable{"unsimulable_included_nan.xml", ": unsimulable_part_nan.xml:3: site \"marker\": size is nan"},
        Unsimulable{"unsimulable_mass_nan.urdf", ":5: mass in link \"leg\": value is nan"},
        Unsimulable{"unsimulable_dense.rrb", ": body \"world\": mass with the bodies below it is inf"}));

TEST_F(SimTest, AnIncludeThatIsAFifoIsRefusedBeforeMujocoBlocksOnIt) {
  const fs::path dir = fs::path(::testing::TempDir()) / "sigel_model_check_fifo";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(::mkfifo((dir / "part.xml").c_str(), 0600), 0);
  const std::string model = (dir / "robot.xml").string();
  std::ofstream(model) << Leg("", "", "", "<include file=\"part.xml\"/>");
  EXPECT_EQ(LoadError(model), model + ":5: " + (dir / "part.xml").string() +
                                  ": is not a regular file (a device, FIFO or socket), not an included model file");
  // a FIFO beside a mesh's name is refused too, wherever the compiler's meshdir puts it
  fs::create_directories(dir / "meshes");
  ASSERT_EQ(::mkfifo((dir / "meshes" / "leg.stl").c_str(), 0600), 0);
  std::ofstream(model) << Leg("", "", "", "<compiler meshdir=\"meshes\"/><asset><mesh file=\"leg.stl\"/></asset>");
  EXPECT_NE(LoadError(model).find("leg.stl: is not a regular file"), std::string::npos) << LoadError(model);
}

// found by the fuzzer: a file, or an included file, that is XML without a root element
TEST_F(SimTest, AModelFileWithoutARootElementIsAnErrorNamingIt) {
  const fs::path dir = fs::path(::testing::TempDir()) / "sigel_model_check_no_root";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string empty = (dir / "empty.xml").string();
  std::ofstream(empty) << "<?xml version=\"1.0\"?>\n<!-- nothing here -->\n";
  EXPECT_NE(LoadError(empty).find(empty), std::string::npos) << LoadError(empty);
  std::ofstream((dir / "part.xml").string()) << "<?xml version=\"1.0\"?>\n";
  const std::string model = (dir / "robot.xml").string();
  std::ofstream(model) << Leg("", "", "", "<include file=\"part.xml\"/>");
  EXPECT_FALSE(LoadError(model).empty());
}

TEST_F(SimTest, NamesAndTextsMayReadAsNumbers) {
  // a body named "inf" and a text "nan" are names, not numbers
  const fs::path dir = fs::path(::testing::TempDir()) / "sigel_model_check_names";
  fs::create_directories(dir);
  const std::string model = (dir / "robot.xml").string();
  std::string xml = Leg("", "", "", "<custom><text name=\"note\" data=\"nan\"/></custom>");
  xml.replace(xml.find("name=\"leg\""), 10, "name=\"inf\"");
  std::ofstream(model) << xml;
  EXPECT_EQ(LoadError(model), "");
}

}  // namespace
}  // namespace sigel::sim
