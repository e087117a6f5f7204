// Fuzz-style run: random programs on random machine settings and hostile sensor readings, run long
// enough to reach every corner; the sanitize preset turns any undefined behaviour into a failure.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/rng.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/effective_code.h"
#include "sigel/vm/machine.h"
#include "sigel/vm/program_generator.h"

namespace sigel::vm {
namespace {

constexpr int kPrograms = 10000;
constexpr int kSteps = 10000;

double HostileReading(Rng& rng) {
  switch (rng.Below(8)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return -std::numeric_limits<double>::infinity();
    case 2:
      return std::numeric_limits<double>::infinity();
    case 3:
      return rng.Unit() * 1e6 - 5e5;
    case 4:
      return 1.0;
    default:
      return rng.Unit();
  }
}

TEST(MachineFuzz, RandomProgramsAtRandomWidthsRunWithoutUndefinedBehaviour) {
  Rng rng(31337);
  std::uint64_t executed = 0;
  std::uint64_t commands = 0;
  std::vector<ActuatorCommand> buffer;
  for (int trial = 0; trial < kPrograms; ++trial) {
    ControllerDef def;
    def.registers = static_cast<int>(rng.Uniform(1, kMaxRegisters));
    def.register_bits = static_cast<int>(rng.Uniform(1, kMaxRegisterBits));
    def.max_delay_ms = static_cast<int>(rng.Uniform(0, 200));
    def.instruction_time = static_cast<double>(rng.Uniform(1, 2000)) * 1e-6;
    def.move_time = static_cast<double>(rng.Uniform(1, 100000)) * 1e-6;
    ASSERT_NO_THROW(Validate(def));
    const Program program = RandomProgram(def.language, 1, 300, rng);
    const DecodedProgram decoded = rng.Below(4) == 0 ? DecodeEffective(program, def) : Decode(program, def);
    std::vector<double> sensors(static_cast<std::size_t>(rng.Uniform(0, 6)));
    const int actuators = static_cast<int>(rng.Uniform(0, 6));
    const Ticks step = rng.Uniform(100'000, 10'000'000);
    buffer.resize(decoded.MaxCommandsPerRun(step));

    Machine machine;
    machine.Reset(decoded);
    const std::int32_t lo = -(1 << (def.register_bits - 1));
    const std::int32_t hi = (1 << (def.register_bits - 1)) - 1;
    for (int s = 0; s < kSteps; ++s) {
      if (s % 97 == 0) {
        for (double& v : sensors) v = HostileReading(rng);
      }
      const Ticks start = machine.now();
      const std::size_t n = machine.Run(decoded, step, sensors, actuators, buffer);
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_GE(buffer[i].actuator, 0);
        ASSERT_LT(buffer[i].actuator, actuators);
        ASSERT_TRUE(buffer[i].value >= -1.0 && buffer[i].value <= 1.0);
        ASSERT_GE(buffer[i].time, start);
        ASSERT_LT(buffer[i].time, start + step);
      }
      commands += n;
    }
    for (int r = 0; r < def.registers; ++r) {
      ASSERT_GE(machine.Register(r), lo);
      ASSERT_LE(machine.Register(r), hi);
    }
    ASSERT_TRUE(decoded.code.empty() || machine.pc() < decoded.code.size());
    executed += machine.executed();
  }
  EXPECT_GT(executed, std::uint64_t{kPrograms} * 1000);
  EXPECT_GT(commands, 0u);
}

}  // namespace
}  // namespace sigel::vm
