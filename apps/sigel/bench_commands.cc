// sigel bench: speed measurements printed as "key: value" lines, the headline figure last.
#include <chrono>
#include <cstdint>
#include <memory>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "bench/vm_workload.h"
#include "sigel/common/error.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/machine.h"

namespace sigel::app {

namespace {

struct VmBenchOptions {
  double seconds = 2.0;
  std::uint64_t seed = 1;
  std::size_t lines = 300;
};

// runs the workload for about `seconds` of wall time; returns instructions per wall second
double MeasureInstructionsPerSecond(bench::VmWorkload& w, double seconds) {
  using Clock = std::chrono::steady_clock;
  vm::Machine machine;
  machine.Reset(w.decoded);
  w.Run(machine, 10);  // warm-up
  const std::uint64_t before = machine.executed();
  const auto start = Clock::now();
  double elapsed = 0.0;
  std::uint64_t sink = 0;
  while (elapsed < seconds) {
    sink += w.Run(machine, 64);
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  if (sink == UINT64_MAX) fmt::print("\n");  // keeps the commands observable
  return static_cast<double>(machine.executed() - before) / elapsed;
}

void BenchVm(const VmBenchOptions& o) {
  if (!(o.seconds > 0.0)) throw InputError("--seconds must be positive");
  if (o.lines == 0) throw InputError("--lines must be at least 1");
  bench::VmWorkload full = bench::VmWorkload::Make(o.seed, o.lines, vm::kTicksPerSecond, false);
  bench::VmWorkload stripped = bench::VmWorkload::Make(o.seed, o.lines, vm::kTicksPerSecond, true);
  bench::VmWorkload per_step = bench::VmWorkload::Make(o.seed, o.lines, 2 * vm::kTicksPerMillisecond, false);
  fmt::print(
      "program: {} random lines (seed {}), all 15 instructions, {} registers x {} bits, 12 sensors, "
      "12 actuators\n",
      o.lines, o.seed, full.def.registers, full.def.register_bits);
  fmt::print("effective_lines: {}\n", stripped.decoded.code.size());
  const double per_step_rate = MeasureInstructionsPerSecond(per_step, o.seconds / 4);
  fmt::print("instructions_per_second_2ms_steps: {:.0f}\n", per_step_rate);
  const double stripped_rate = MeasureInstructionsPerSecond(stripped, o.seconds / 4);
  fmt::print("instructions_per_second_stripped: {:.0f}\n", stripped_rate);
  const double rate = MeasureInstructionsPerSecond(full, o.seconds / 2);
  fmt::print("instructions_per_second: {:.0f}\n", rate);
}

}  // namespace

void AddBenchCommands(CLI::App& app) {
  CLI::App* bench_cmd = app.add_subcommand("bench", "measure speed");
  bench_cmd->require_subcommand(1);
  auto vm_opts = std::make_shared<VmBenchOptions>();
  CLI::App* vm_cmd = bench_cmd->add_subcommand(
      "vm", "interpreter speed on a random program, in 1 s simulated budgets (last line: instructions_per_second)");
  vm_cmd->add_option("--seconds", vm_opts->seconds, "wall seconds to measure")->capture_default_str();
  vm_cmd->add_option("--seed", vm_opts->seed, "seed of the random program")->capture_default_str();
  vm_cmd->add_option("--lines", vm_opts->lines, "program length")->capture_default_str();
  vm_cmd->callback([vm_opts] { BenchVm(*vm_opts); });
}

}  // namespace sigel::app
