// One evaluation: reset -> loop { VM runs one timestep's budget -> mj_step -> fitness observes }
// until the duration is reached or the fitness is decided. An Episode is one worker's scratch
// state (mjData, VM, buffers), reused across evaluations; nothing is allocated inside the loop.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "sigel/sim/episode_result.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/mujoco_ptr.h"
#include "sigel/sim/robot.h"
#include "sigel/sim/trajectory.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/machine.h"

namespace sigel::sim {

struct SimulationDef {
  // the step is the robot's (its model's opt.timestep)
  double duration = 60.0;  // s simulated per evaluation
  // wall-clock seconds an evaluation may take (SIGEL's timeout), checked every 256 steps; one
  // that takes longer ends with EndReason::kWallTime and scores 0. 0 = no limit. A limit makes
  // results depend on the machine's speed: off by default.
  double max_wall_seconds = 0.0;
};

class Episode {
 public:
  explicit Episode(const Robot& robot);

  // the robot must be the one this episode was made for; `program` decoded for its controller;
  // `record` (optional) receives the state after the reset and after every step
  EpisodeResult Run(const Robot& robot, const vm::DecodedProgram& program, const SimulationDef& sim,
                    const FitnessDef& fitness, Trajectory* record = nullptr);

  const mjData& data() const { return *data_; }

 private:
  DataPtr data_;
  vm::Machine machine_;
  FitnessMeter meter_;
  std::vector<double> sensors_;
  std::vector<vm::ActuatorCommand> commands_;
  std::vector<vm::Ticks> hold_until_;  // force actuators return to rest after move_time
};

// one episode recorded at `frame_rate` frames per simulated second (the replay's): its result
// and what it recorded
struct RecordedEpisode {
  EpisodeResult result;
  Trajectory trajectory;
};
RecordedEpisode RecordEpisode(const Robot& robot, const vm::DecodedProgram& program, const SimulationDef& sim,
                              const FitnessDef& fitness, double frame_rate, bool trace = false);

}  // namespace sigel::sim
