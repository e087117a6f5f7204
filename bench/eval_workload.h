// The evaluation workload shared by `sigel bench eval` and the Google Benchmark suite: full
// episodes (VM + physics + fitness) of a random program, and the bare mj_step loop that replays
// the controls those episodes produced, on the same model.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sigel/sim/episode.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program.h"

namespace sigel::bench {

struct EvalWorkload {
  sim::Robot robot;
  vm::Program program;
  vm::DecodedProgram decoded;
  sim::SimulationDef simulation;
  sim::FitnessDef fitness;
  std::vector<double> controls;  // steps x actuators, as the episode applied them
  std::int64_t steps = 0;

  // a `lines`-line random program (SIGEL's walking instruction weights) on `robot_name`
  static EvalWorkload Make(const std::string& robot_name, std::uint64_t seed, std::size_t lines, double duration);

  // one full episode; returns its steps
  std::int64_t RunEpisode(sim::Episode& episode) const;
  // the same steps with the recorded controls and nothing else; returns its steps
  std::int64_t RunBare(mjData& data) const;
};

}  // namespace sigel::bench
