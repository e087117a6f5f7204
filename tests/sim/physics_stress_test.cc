// Physics under stress: random programs on robots with extreme settings (huge torques, tiny and
// large timesteps, every fitness function) end without a crash, a hang or a non-finite result,
// each with its reason. SIGEL_STRESS_PROGRAMS sets how many (default 1200; the full study runs
// 100,000: see docs/development.md); the counts per end reason are printed.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sigel/common/rng.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/mujoco_errors.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_generator.h"
#include "tests/sim/sim_test_util.h"

namespace sigel::sim {
namespace {

using testing::DataPath;

std::string Label(const std::string& what, double timestep) {
  return fmt::format("{}, timestep {:g} s", what, timestep);
}

struct Setting {
  std::string label;
  RobotDef def;
};

std::vector<Setting> Settings() {
  std::vector<Setting> out;
  for (double timestep : {1e-5, 0.002, 0.05, 0.1}) {
    for (const std::string& builtin : BuiltinRobotNames()) {
      RobotDef def;
      def.model = builtin;
      def.settle_time = 0.05;
      def.timestep = timestep;
      out.push_back({Label(builtin, timestep), def});
    }
    // sigel's own motors on a model without actuators, a million N·m each
    RobotDef huge;
    huge.model = DataPath("no_actuators.xml");
    huge.motor_torque = 1e6;
    huge.settle_time = 0.05;
    huge.timestep = timestep;
    out.push_back({Label("no_actuators, 1e6 N·m motors", timestep), huge});
    RobotDef servo = huge;
    servo.add_actuators = AddedActuators::kPosition;
    out.push_back({Label("no_actuators, 1e6 N·m servos", timestep), servo});
  }
  return out;
}

int Programs() {
  const char* v = std::getenv("SIGEL_STRESS_PROGRAMS");
  return v != nullptr ? std::atoi(v) : 1200;
}

TEST(PhysicsStress, RandomProgramsWithExtremeSettingsEndWithAReasonAndAFiniteResult) {
  InstallMujocoHandlers();
  const std::vector<Setting> settings = Settings();
  std::vector<Robot> robots;
  for (const Setting& s : settings) robots.push_back(Robot::Load(s.def));
  std::vector<Episode> episodes;
  for (const Robot& r : robots) episodes.emplace_back(r);
  vm::ControllerDef controller;
  controller.register_bits = 16;
  controller.move_time = 0.001;
  constexpr auto kFunctions = kFitnessFunctions.values;
  std::map<std::string, int> ends;
  Rng rng(2026);
  const int n = Programs();
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i) % settings.size();
    SimulationDef sim;
    sim.duration = 100 * settings[k].def.timestep;  // 100 steps: tiny timesteps stay affordable
    FitnessDef fitness;
    fitness.function = kFunctions[static_cast<std::size_t>(i / static_cast<int>(settings.size())) % kFunctions.size()];
    const vm::DecodedProgram program = vm::Decode(vm::RandomProgram(controller.language, 1, 200, rng), controller);
    const EpisodeResult r = episodes[k].Run(robots[k], program, sim, fitness);
    ASSERT_TRUE(std::isfinite(r.fitness) && std::isfinite(r.distance))
        << settings[k].label << ", program " << i << ": fitness " << r.fitness << ", end "
        << EndReasonName(r.end_reason);
    ASSERT_LE(r.steps, 100) << settings[k].label << ", program " << i;
    const bool blew_up = r.end_reason == EndReason::kNonFinite || r.end_reason == EndReason::kMujocoWarning ||
                         r.end_reason == EndReason::kMujocoError;
    if (blew_up) {
      ASSERT_EQ(r.fitness, 0.0) << settings[k].label << ", program " << i;  // a blow-up scores nothing
    }
    ++ends[settings[k].label + ": " + std::string(EndReasonName(r.end_reason))];
  }
  TakeMujocoWarning();
  std::cout << "physics stress: " << n << " random programs on " << settings.size() << " settings\n";
  for (const auto& [what, count] : ends) std::cout << "  " << what << ": " << count << "\n";
}

}  // namespace
}  // namespace sigel::sim
