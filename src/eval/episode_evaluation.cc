#include "sigel/eval/episode_evaluation.h"

#include "sigel/vm/decoded_program.h"

namespace sigel::eval {

sim::EpisodeResult Evaluate(const EvalSetup& setup, sim::Episode& episode, const vm::Program& program) {
  const vm::DecodedProgram decoded = vm::Decode(program, setup.controller);
  return episode.Run(*setup.robot, decoded, setup.simulation, setup.fitness);
}

}  // namespace sigel::eval
