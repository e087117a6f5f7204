// Google Benchmark micro-benchmarks of the controller interpreter.
#include <benchmark/benchmark.h>

#include "bench/vm_workload.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/machine.h"

namespace {

using sigel::bench::VmWorkload;
using sigel::vm::kTicksPerMillisecond;
using sigel::vm::kTicksPerSecond;

void RunWorkload(benchmark::State& state, VmWorkload w) {
  sigel::vm::Machine machine;
  machine.Reset(w.decoded);
  for (auto _ : state) benchmark::DoNotOptimize(w.Run(machine, 1));
  state.counters["instructions/s"] =
      benchmark::Counter(static_cast<double>(machine.executed()), benchmark::Counter::kIsRate);
}

// long budgets: raw interpreter throughput
void Interpreter300Lines(benchmark::State& state) {
  RunWorkload(state, VmWorkload::Make(1, 300, kTicksPerSecond, false));
}
BENCHMARK(Interpreter300Lines);

void Interpreter300LinesStripped(benchmark::State& state) {
  RunWorkload(state, VmWorkload::Make(1, 300, kTicksPerSecond, true));
}
BENCHMARK(Interpreter300LinesStripped);

// one 2 ms physics step per call: the per-call overhead an episode pays
void InterpreterPerStep(benchmark::State& state) {
  RunWorkload(state, VmWorkload::Make(1, 300, 2 * kTicksPerMillisecond, false));
}
BENCHMARK(InterpreterPerStep);

}  // namespace
