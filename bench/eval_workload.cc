#include "bench/eval_workload.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "sigel/common/rng.h"
#include "sigel/sim/trajectory.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/program_generator.h"

namespace sigel::bench {

EvalWorkload EvalWorkload::Make(const std::string& robot_name, std::uint64_t seed, std::size_t lines, double duration) {
  sim::RobotDef def;
  def.model = robot_name;
  vm::ControllerDef controller;
  controller.language = vm::Language::SigelWalking();
  sim::SimulationDef simulation;
  simulation.duration = duration;
  EvalWorkload w{sim::Robot::Load(def), {}, {}, simulation, {}, {}, 0};
  Rng rng(seed);
  w.program = vm::RandomProgram(controller.language, lines, lines, rng);
  w.decoded = vm::Decode(w.program, controller);

  // one recorded episode gives the controls for the bare loop
  sim::Episode episode(w.robot);
  sim::Trajectory trace(w.robot, 0.0, true);
  const sim::EpisodeResult r = episode.Run(w.robot, w.decoded, w.simulation, w.fitness, &trace);
  w.steps = r.steps;
  const auto nu = static_cast<std::size_t>(w.robot.model().nu);
  w.controls.assign(trace.controls().begin() + static_cast<std::ptrdiff_t>(nu), trace.controls().end());
  return w;
}

std::int64_t EvalWorkload::RunEpisode(sim::Episode& episode) const {
  return episode.Run(robot, decoded, simulation, fitness).steps;
}

std::int64_t EvalWorkload::RunBare(mjData& data) const {
  const mjModel& m = robot.model();
  robot.Reset(data);
  const auto nu = static_cast<std::size_t>(m.nu);
  for (std::int64_t k = 0; k < steps; ++k) {
    std::copy_n(controls.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k) * nu), nu, data.ctrl);
    mj_step(&m, &data);
  }
  return steps;
}

}  // namespace sigel::bench
