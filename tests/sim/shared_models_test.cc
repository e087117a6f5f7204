// Real models that the MuJoCo community uses (Menagerie, dm_control, Gymnasium), loaded unedited
// from ../shared/models beside the project (SOURCES.md there says where each comes from). The
// tests skip, saying so, where that folder is absent.
#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sigel/sim/episode.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/program_text.h"
#include "tests/sim/sim_test_util.h"

namespace sigel::sim {
namespace {

using testing::DecodeText;
using testing::SimTest;

const std::filesystem::path kModels = std::filesystem::path(SIGEL_SOURCE_DIR) / ".." / "shared" / "models";

class SharedModelTest : public SimTest {
 protected:
  void SetUp() override {
    SimTest::SetUp();
    if (!std::filesystem::is_directory(kModels)) {
      GTEST_SKIP() << "no shared models at " << kModels.lexically_normal().string()
                   << ": the tests of third-party robot models are skipped";
    }
  }

  static Robot Load(const std::string& file, const std::string& keyframe = "") {
    RobotDef def;
    def.model = (kModels / file).string();
    def.keyframe = keyframe;
    return Robot::Load(def);  // the quickstart's timestep
  }
};

struct SharedModel {
  const char* label;
  const char* file;
  const char* keyframe;
  const char* name;  // the model's own
  bool rests;        // comes to rest within the default settle time
};

void PrintTo(const SharedModel& s, std::ostream* os) { *os << s.file << (*s.keyframe ? " " : "") << s.keyframe; }
std::string Label(const ::testing::TestParamInfo<SharedModel>& info) { return info.param.label; }

const SharedModel kA1{"a1", "menagerie_unitree_a1/scene.xml", "", "a1 scene", true};
const SharedModel kBarkour{"barkour", "menagerie_google_barkour_v0/scene.xml", "", "barkour v0 scene", true};
const SharedModel kBarkourStanding{"barkour_standing", "menagerie_google_barkour_v0/scene.xml", "standing",
                                   "barkour v0 scene", true};
const SharedModel kBarkourUrdf{"barkour_urdf", "menagerie_google_barkour_v0/barkour_v0.urdf", "", "barkour", true};
const SharedModel kHalfCheetah{"half_cheetah", "gym_half_cheetah/half_cheetah.xml", "", "cheetah", true};
const SharedModel kDmQuadruped{"dmc_quadruped", "dmc_quadruped/quadruped.xml", "", "quadruped", false};
const SharedModel kHumanoid{"humanoid", "gym_humanoid/humanoid.xml", "", "humanoid", false};

class EverySharedModel : public SharedModelTest, public ::testing::WithParamInterface<SharedModel> {};

TEST_P(EverySharedModel, LoadsUneditedAndSettles) {
  const Robot robot = Load(GetParam().file, GetParam().keyframe);
  EXPECT_EQ(robot.name(), GetParam().name);
  EXPECT_FALSE(robot.actuators().empty());
  const SettleReport& r = robot.settle();
  EXPECT_TRUE(r.ran);
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_LE(r.seconds, 2.0 + 1e-9);
  if (GetParam().rests) {
    EXPECT_TRUE(r.at_rest) << DescribeSettle(r);
  }
  EXPECT_GT(r.torso_height, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Models, EverySharedModel,
                         ::testing::Values(kA1, kBarkour, kBarkourStanding, kBarkourUrdf, kHalfCheetah, kDmQuadruped,
                                           kHumanoid),
                         Label);

class StandingSharedModel : public SharedModelTest, public ::testing::WithParamInterface<SharedModel> {};

TEST_P(StandingSharedModel, AProgramWithoutMoveKeepsTheTorsoInsideTheHeightBandFor10s) {
  const Robot robot = Load(GetParam().file, GetParam().keyframe);
  Episode episode(robot);
  SimulationDef sim;
  sim.duration = 10.0;
  FitnessDef fitness;
  fitness.height_band = 0.1;  // the quickstart's
  const EpisodeResult r = episode.Run(robot, DecodeText("LOAD 0,0\n"), sim, fitness);
  EXPECT_EQ(EndReasonName(r.end_reason), "duration");
  EXPECT_EQ(r.steps, 5000);
  EXPECT_NEAR(episode.data().xpos[3 * robot.torso() + 2], robot.settle().torso_height, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Models, StandingSharedModel, ::testing::Values(kA1, kBarkour, kBarkourStanding, kHalfCheetah),
                         Label);

TEST_F(SharedModelTest, DmControlsQuadrupedIsTheTorsoNotTheBall) {
  const Robot robot = Load(kDmQuadruped.file);
  EXPECT_STREQ(mj_id2name(&robot.model(), mjOBJ_BODY, robot.torso()), "torso");
  EXPECT_EQ(robot.actuators().size(), 12u);
}

TEST_F(SharedModelTest, TheBarkourUrdfLoadsWithItsMeshes) {
  // its paths say meshes/NAME.stl; the files are in assets/
  const Robot robot = Load(kBarkourUrdf.file);
  const mjModel& m = robot.model();
  EXPECT_EQ(m.nmesh, 14);
  int mesh_geoms = 0;
  for (int g = 0; g < m.ngeom; ++g) mesh_geoms += m.geom_type[g] == mjGEOM_MESH ? 1 : 0;
  EXPECT_GT(mesh_geoms, 14);
  EXPECT_STREQ(mj_id2name(&m, mjOBJ_BODY, robot.torso()), "torso_asm_1");
  EXPECT_EQ(robot.actuators().size(), 12u);
}

TEST_F(SharedModelTest, TheOscillatorMovesTheHalfCheetahAlongX) {
  const Robot robot = Load(kHalfCheetah.file);
  const DataPtr start = MakeData(robot.model());
  robot.Reset(*start);
  Episode episode(robot);
  SimulationDef sim;
  sim.duration = 10.0;
  FitnessDef fitness;
  fitness.function = FitnessFunction::kDistance;
  const vm::Program oscillator =
      vm::LoadProgramFile(std::string(SIGEL_SOURCE_DIR) + "/experiments/programs/oscillator.txt");
  const EpisodeResult r = episode.Run(robot, vm::Decode(oscillator, {}), sim, fitness);
  EXPECT_EQ(r.end_reason, EndReason::kDuration);
  const mjtNum* from = start->xpos + 3 * robot.torso();
  const mjtNum* to = episode.data().xpos + 3 * robot.torso();
  EXPECT_GT(std::abs(to[0] - from[0]), 0.5);  // m in 10 s
  EXPECT_EQ(to[1], from[1]);                  // planar: no sideways motion at all
}

}  // namespace
}  // namespace sigel::sim
