// The mutable state of the controller machine (one per worker) and the interpreter loop.
// It sees the world only as a span of sensor readings and answers with actuator commands,
// so it runs and is tested without any physics.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "sigel/vm/controller_def.h"
#include "sigel/vm/decoded_program.h"

namespace sigel::vm {

// --- input and output -------------------------------------------------------

// a MOVE: actuator (R[a] mod actuators) gets value R0 / (2^(w-1) - 1), clamped to [-1, 1];
// `time` is when the MOVE started, in ticks since the reset
struct ActuatorCommand {
  std::int32_t actuator = 0;
  double value = 0.0;
  Ticks time = 0;

  bool operator==(const ActuatorCommand&) const = default;
};

// reading s in [0, 1] (clamped; NaN reads 0) -> floor(s * (2^w - 1)) - 2^(w-1)
std::int32_t SensorToRegister(double s, int register_bits);

// SIGEL 1.3's scaling: trunc(s * 2^w - 2^(w-1)) wrapped to w bits, so s = 1 reads as the minimum
std::int32_t SensorToRegisterSigel13(double s, int register_bits);

// register value -> command in [-1, 1]; at width 1 the divisor is 1
double RegisterToCommand(std::int32_t r0, int register_bits);

// --- machine ----------------------------------------------------------------

class Machine {
 public:
  // registers 0, flag false, at the program's entry, time 0
  void Reset(const DecodedProgram& program);

  // Runs every instruction that starts before now + budget, then advances now by the budget;
  // an instruction that ends later delays the next ones (carried-over time). SENSE reads
  // sensors[R[a] mod size] (no sensors: R0 unchanged); MOVE writes a command to `commands`
  // (no actuators: nothing). Returns the number of commands written; `commands` must hold
  // program.MaxCommandsPerRun(budget). A program decoded under the sigel-1.3 profile runs by
  // SIGEL's rules instead (docs/vm.md), its time account kept in seconds as SIGEL keeps it.
  std::size_t Run(const DecodedProgram& program, Ticks budget, std::span<const double> sensors, int actuators,
                  std::span<ActuatorCommand> commands);

  // --- state, for tests, display and export ---------------------------------
  std::int32_t Register(int index) const { return registers_[static_cast<std::size_t>(index)]; }
  bool flag() const { return flag_; }
  std::uint32_t pc() const { return pc_; }
  Ticks now() const { return now_; }
  Ticks next_start() const { return next_start_; }
  std::uint64_t executed() const { return executed_; }

 private:
  template <Compat kCompat>
  std::size_t RunAs(const DecodedProgram& program, Ticks budget, std::span<const double> sensors, int actuators,
                    std::span<ActuatorCommand> commands);

  std::array<std::int32_t, kMaxRegisters> registers_{};
  bool flag_ = false;
  std::uint32_t pc_ = 0;
  Ticks now_ = 0;           // start of the current budget
  Ticks next_start_ = 0;    // when the instruction at pc_ starts
  double remainder_ = 0.0;  // sigel-1.3 profile: SIGEL's remainder of the last command, s
  std::uint64_t executed_ = 0;
};

}  // namespace sigel::vm
