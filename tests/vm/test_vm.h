// A program text decoded and run on a fresh machine, for the vm tests.
#pragma once

#include <string_view>
#include <vector>

#include "sigel/vm/controller_def.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/machine.h"
#include "sigel/vm/program_text.h"

namespace sigel::vm::testing {

struct TestVm {
  ControllerDef def;
  DecodedProgram decoded;
  Machine machine;

  explicit TestVm(std::string_view text, ControllerDef d = {}) : def(d) {
    Validate(def);
    decoded = Decode(ParseProgram(text), def);
    machine.Reset(decoded);
  }

  // one budget; returns the commands it issued
  std::vector<ActuatorCommand> Run(Ticks budget, const std::vector<double>& sensors = {}, int actuators = 0) {
    std::vector<ActuatorCommand> out(decoded.MaxCommandsPerRun(budget));
    out.resize(machine.Run(decoded, budget, sensors, actuators, out));
    return out;
  }

  // runs exactly `count` instructions of ordinary duration (no MOVE, no DELAY wait)
  void Execute(int count, const std::vector<double>& sensors = {}) {
    Run(count * InstructionTicks(def, Opcode::kAdd), sensors);
  }

  std::int32_t R(int i) const { return machine.Register(i); }
};

inline ControllerDef Width(int bits, int registers = 8) {
  ControllerDef def;
  def.register_bits = bits;
  def.registers = registers;
  return def;
}

}  // namespace sigel::vm::testing
