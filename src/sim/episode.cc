#include "sigel/sim/episode.h"

#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/sim/mujoco_errors.h"

namespace sigel::sim {

Episode::Episode(const Robot& robot)
    : data_(MakeData(robot.model())), sensors_(robot.channels().size()), hold_until_(robot.actuators().size(), 0) {
  if (!data_) throw InputError(robot.path() + ": MuJoCo could not allocate simulation data");
}

EpisodeResult Episode::Run(const Robot& robot, const vm::DecodedProgram& program, const SimulationDef& sim,
                           const FitnessDef& fitness, Trajectory* record) {
  const mjModel& m = robot.model();
  mjData& d = *data_;
  const vm::Ticks step = vm::SecondsToTicks(m.opt.timestep);
  const auto steps = static_cast<std::int64_t>(std::llround(sim.duration / m.opt.timestep));
  commands_.resize(program.MaxCommandsPerRun(step));  // allocates only when a longer MOVE table is needed
  const int nu = static_cast<int>(robot.actuators().size());

  robot.Reset(d);
  machine_.Reset(program);
  std::fill(hold_until_.begin(), hold_until_.end(), 0);
  meter_.Start(fitness, m, d, robot.torso(), steps);

  EpisodeResult result;
  bool valid = true;
  if (record != nullptr) {
    robot.ReadSensors(d, sensors_);
    record->Record(d, sensors_);
  }
  auto step_once = [&m, &d] { mj_step(&m, &d); };
  const bool timed = sim.max_wall_seconds > 0.0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(timed ? sim.max_wall_seconds : 0.0));
  for (std::int64_t k = 0; k < steps; ++k) {
    if (timed && (k & 255) == 255 && std::chrono::steady_clock::now() > deadline) {
      result.end_reason = EndReason::kWallTime;
      valid = false;
      break;
    }
    const vm::Ticks now = machine_.now();
    for (int a = 0; a < nu; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      if (hold_until_[ua] != 0 && hold_until_[ua] <= now) {
        d.ctrl[a] = robot.actuators()[ua].rest;
        hold_until_[ua] = 0;
      }
    }
    robot.ReadSensors(d, sensors_);
    const std::size_t n = machine_.Run(program, step, sensors_, nu, commands_);
    for (std::size_t i = 0; i < n; ++i) {
      const vm::ActuatorCommand& c = commands_[i];
      d.ctrl[c.actuator] = robot.Control(c.actuator, c.value);
      if (robot.actuators()[static_cast<std::size_t>(c.actuator)].kind == ActuatorKind::kForce) {
        // SIGEL 1.3 counts a drive's time from the step that issued its command (docs/vm.md#the-sigel-13-profile)
        const vm::Ticks from = program.compat == vm::Compat::kSigel13 ? now : c.time;
        hold_until_[static_cast<std::size_t>(c.actuator)] = from + program.move_duration;
      }
    }
    if (!GuardMujoco(step_once)) {
      result.end_reason = EndReason::kMujocoError;
      valid = false;
      mj_resetData(&m, &d);  // MuJoCo's stack in it is left unbalanced
      break;
    }
    ++result.steps;
    if (record != nullptr) record->Record(d, sensors_);
    if (AnyMujocoWarning(d)) {
      result.end_reason = EndReason::kMujocoWarning;
      valid = false;
      break;
    }
    const mjtNum* p = d.xpos + 3 * robot.torso();
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      result.end_reason = EndReason::kNonFinite;
      valid = false;
      break;
    }
    if (!meter_.Observe(m, d)) {
      result.end_reason = meter_.stop_reason();
      break;
    }
  }
  TakeMujocoWarning();
  result.simulated_seconds = static_cast<double>(result.steps) * m.opt.timestep;
  result.fitness = meter_.Finish(d, sim.duration, valid);
  result.distance = valid ? meter_.Distance(d) : 0.0;
  return result;
}

RecordedEpisode RecordEpisode(const Robot& robot, const vm::DecodedProgram& program, const SimulationDef& sim,
                              const FitnessDef& fitness, double frame_rate, bool trace) {
  RecordedEpisode recorded{{}, Trajectory(robot, frame_rate, trace)};
  Episode episode(robot);
  recorded.result = episode.Run(robot, program, sim, fitness, &recorded.trajectory);
  return recorded;
}

}  // namespace sigel::sim
