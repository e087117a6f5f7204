#include "bench/vm_workload.h"

#include <cstdint>

#include "sigel/common/rng.h"
#include "sigel/vm/effective_code.h"
#include "sigel/vm/program_generator.h"

namespace sigel::bench {

VmWorkload VmWorkload::Make(std::uint64_t seed, std::size_t lines, vm::Ticks budget, bool strip_introns) {
  VmWorkload w;
  Rng rng(seed);
  w.program = vm::RandomProgram(w.def.language, lines, lines, rng);
  w.decoded = strip_introns ? vm::DecodeEffective(w.program, w.def) : vm::Decode(w.program, w.def);
  for (int i = 0; i < 12; ++i) w.sensors.push_back(rng.Unit());
  w.budget = budget;
  w.commands.resize(w.decoded.MaxCommandsPerRun(budget));
  return w;
}

std::uint64_t VmWorkload::Run(vm::Machine& machine, int calls) {
  std::uint64_t issued = 0;
  for (int i = 0; i < calls; ++i) issued += machine.Run(decoded, budget, sensors, actuators, commands);
  return issued;
}

}  // namespace sigel::bench
