#include "sigel/config/experiment.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sigel/common/error.h"

namespace sigel::config {
namespace {

constexpr const char* kDesignExample = R"(
name = "exp2-high-crossover"
seed = 1
runs = 5
[robot]
model = "quadruped"
lock_joints = []
[simulation]
timestep = 0.002
duration = 60.0
[controller]
registers = 8
register_bits = 8
max_delay_ms = 5000
instruction_time = 0.001
move_time = 0.1
[controller.instructions]
ADD = 850
MOVE = 1000
[evolution]
population = 100
generations = 300
tournaments_per_generation = 0.5
min_length = 100
max_length = 1000
reproduction = 15
mutation = 5
crossover = 80
[fitness]
function = "nice_walking"
height_band = 0.5
[init]
import = ""
import_fraction = 0.0
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseExperiment(text, "exp.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Experiment, ParsesTheDesignExample) {
  const Experiment e = ParseExperiment(kDesignExample, "exp.toml");
  EXPECT_EQ(e.name, "exp2-high-crossover");
  EXPECT_EQ(e.runs, 5);
  EXPECT_EQ(e.robot.model, "quadruped");
  EXPECT_EQ(e.simulation.duration, 60.0);
  EXPECT_EQ(e.controller.language.Weight(vm::Opcode::kAdd), 850u);
  EXPECT_EQ(e.controller.language.Weight(vm::Opcode::kMove), 1000u);
  EXPECT_FALSE(e.controller.language.Allows(vm::Opcode::kJmp));  // absent = not allowed
  EXPECT_EQ(e.evolution.crossover, 80);
  EXPECT_EQ(e.fitness.function, sim::FitnessFunction::kNiceWalking);
}

TEST(Experiment, FormattingRoundTripsEveryParameter) {
  Experiment e = ParseExperiment(kDesignExample, "exp.toml");
  e.robot.lock_joints = {"leg1_knee", "a \"quoted\" name"};
  e.robot.sense_contacts = true;
  e.robot.keyframe = "standing";
  e.robot.settle_time = 0.75;
  e.robot.add_actuators = sim::AddedActuators::kPosition;
  e.robot.timestep = 0.01 + 0.02;  // not a short decimal
  e.simulation.max_wall_seconds = 2.5;
  e.evolution.segment_swap = 0.25;
  e.fitness.function = sim::FitnessFunction::kAdaptive;
  e.init.import = "/data/pop";
  e.init.import_fraction = 0.5;
  const std::string text = FormatExperiment(e);
  const Experiment back = ParseExperiment(text, "resolved.toml");
  EXPECT_EQ(FormatExperiment(back), text);
  EXPECT_EQ(back.robot.lock_joints, e.robot.lock_joints);
  EXPECT_EQ(back.robot.keyframe, "standing");
  EXPECT_EQ(back.robot.settle_time, 0.75);
  EXPECT_EQ(back.robot.add_actuators, sim::AddedActuators::kPosition);
  EXPECT_EQ(back.robot.timestep, e.robot.timestep);
  EXPECT_EQ(back.simulation.max_wall_seconds, 2.5);
  EXPECT_EQ(back.controller.language, e.controller.language);
  EXPECT_EQ(back.fitness.function, sim::FitnessFunction::kAdaptive);
}

TEST(Experiment, EmptyFileGivesTheDefaults) {
  const Experiment e = ParseExperiment("", "exp.toml");
  EXPECT_EQ(e.robot.model, "quadruped");
  EXPECT_EQ(e.robot.keyframe, "");
  EXPECT_EQ(e.robot.settle_time, 2.0);
  EXPECT_EQ(e.evolution.population, 100);
  EXPECT_TRUE(e.controller.language.Allows(vm::Opcode::kJmp));  // no table: every instruction
}

TEST(Experiment, UnknownKeysAreErrorsNamingKeyAndLine) {
  EXPECT_EQ(ErrorOf("name = \"x\"\nsed = 3\n"), "exp.toml:2: sed: unknown key");
  EXPECT_EQ(ErrorOf("[robot]\nmodle = \"x\"\n"), "exp.toml:2: robot.modle: unknown key");
  EXPECT_EQ(ErrorOf("[robots]\nmodel = \"x\"\n").rfind("exp.toml:1: robots: unknown key", 0), 0u);
  EXPECT_NE(ErrorOf("[controller.instructions]\nJUMP = 3\n").find("controller.instructions.JUMP: unknown instruction"),
            std::string::npos);
}

TEST(Experiment, BadValuesNameTheKey) {
  EXPECT_EQ(ErrorOf("runs = 0\n"), "exp.toml:1: runs: = 0: must be in 1..10000");
  EXPECT_EQ(ErrorOf("[controller]\nregister_bits = 17\n"),
            "exp.toml:2: controller.register_bits: = 17: must be in 1..16 bits");
  EXPECT_EQ(ErrorOf("[robot]\nmodel = 3\n"), "exp.toml:2: robot.model: expected a string");
  EXPECT_EQ(ErrorOf("[simulation]\ntimestep = \"fast\"\n"), "exp.toml:2: simulation.timestep: expected a number");
  EXPECT_NE(ErrorOf("[simulation]\ntimestep = -1.0\n").find("simulation.timestep"), std::string::npos);
  EXPECT_NE(ErrorOf("[fitness]\nfunction = \"fastest\"\n").find("exp.toml:2: fitness.function: \"fastest\" is unknown"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[evolution]\nmin_length = 500\nmax_length = 100\n").find("evolution.min_length"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[controller.instructions]\nADD = 0\n").find("controller.instructions"), std::string::npos);
  EXPECT_NE(ErrorOf("[init]\nimport_fraction = 0.5\n").find("init.import"), std::string::npos);
  EXPECT_NE(ErrorOf("[robot]\nlock_joints = [1, 2]\n").find("robot.lock_joints: expected an array of strings"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("[robot]\nsettle_time = -1\n"),
            "exp.toml:2: robot.settle_time: = -1: must be in [0, 600] s (0 = no settling)");
  EXPECT_EQ(ErrorOf("[robot]\nsettle_time = \"long\"\n"), "exp.toml:2: robot.settle_time: expected a number");
  EXPECT_EQ(ErrorOf("[robot]\nkeyframe = 1\n"), "exp.toml:2: robot.keyframe: expected a string");
  EXPECT_EQ(ErrorOf("[robot]\nadd_actuators = \"velocity\"\n"),
            "exp.toml:2: robot.add_actuators: \"velocity\" is unknown; one of torque, position");
  EXPECT_EQ(ErrorOf("name = \"x\"\nname = \"y\"\n").rfind("exp.toml:2:1: TOML syntax error: name is defined twice", 0), 0u);
  EXPECT_NE(ErrorOf("[controller]\nmove_time = 0\n").find("controller.move_time"), std::string::npos);
}

TEST(Experiment, LoadResolvesModelPathsBesideTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "sigel-experiment-test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "e.toml") << "[robot]\nmodel = \"models/r.xml\"\n[init]\nimport = \"pop\"\n";
  const Experiment e = LoadExperiment((dir / "e.toml").string());
  EXPECT_EQ(e.robot.model, (dir / "models/r.xml").string());
  EXPECT_EQ(e.init.import, (dir / "pop").string());
  std::ofstream(dir / "b.toml") << "[robot]\nmodel = \"hexapod\"\n";
  EXPECT_EQ(LoadExperiment((dir / "b.toml").string()).robot.model, "hexapod");
  std::filesystem::remove_all(dir);
  EXPECT_THROW(LoadExperiment((dir / "none.toml").string()), InputError);
}

}  // namespace
}  // namespace sigel::config
