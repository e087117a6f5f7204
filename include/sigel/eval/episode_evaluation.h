// The episode-running side of an evaluation, for the backends: what every evaluation of an
// experiment shares, and one evaluation of a program on a worker's episode.
#pragma once

#include "sigel/sim/episode.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/program.h"

namespace sigel::eval {

// what every evaluation shares (read-only)
struct EvalSetup {
  const sim::Robot* robot = nullptr;
  vm::ControllerDef controller;
  sim::SimulationDef simulation;
  sim::FitnessDef fitness;
};

// one evaluation on a worker's episode: decode, run. A pure function of (setup, program).
sim::EpisodeResult Evaluate(const EvalSetup& setup, sim::Episode& episode, const vm::Program& program);

}  // namespace sigel::eval
