// The interpreter workload shared by `sigel bench vm` and the Google Benchmark suite: a random
// program on the default controller, run in calls of a fixed simulated budget.
#pragma once

#include <cstdint>
#include <vector>

#include "sigel/vm/controller_def.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/machine.h"
#include "sigel/vm/program.h"

namespace sigel::bench {

struct VmWorkload {
  vm::ControllerDef def;
  vm::Program program;
  vm::DecodedProgram decoded;
  std::vector<double> sensors;
  int actuators = 12;
  vm::Ticks budget = 0;
  std::vector<vm::ActuatorCommand> commands;

  // `lines` random lines over all fifteen instructions, 12 sensors, 12 actuators
  static VmWorkload Make(std::uint64_t seed, std::size_t lines, vm::Ticks budget, bool strip_introns);

  // runs `calls` budgets on `machine`; returns the MOVE commands issued (keeps the work observable)
  std::uint64_t Run(vm::Machine& machine, int calls);
};

}  // namespace sigel::bench
