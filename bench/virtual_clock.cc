#include "bench/virtual_clock.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "sigel/common/rng.h"
#include "sigel/eval/episode_evaluation.h"
#include "sigel/evo/evolution.h"
#include "sigel/experiment/run_set.h"
#include "sigel/sim/episode.h"
#include "sigel/vm/program_binary.h"
#include "sigel/vm/program_generator.h"

namespace sigel::bench {

Hash128 ProgramHash(const vm::Program& program) { return Hash128Of(vm::EncodeProgram(program)); }

eval::EvalOutcome SyntheticJob(std::uint64_t id, const std::vector<double>& samples) {
  eval::EvalOutcome out;
  std::uint64_t s = id ^ 0x5eedULL;
  out.result.fitness = static_cast<double>(SplitMix64(s) % 1000) / 1000.0;
  out.result.steps = 1;
  s = id * 0x9e3779b97f4a7c15ULL;
  out.seconds = samples[SplitMix64(s) % samples.size()];
  return out;
}

std::vector<double> MeasureEpisodes(const config::Experiment& e, const sim::Robot& robot, int n) {
  const eval::EvalSetup setup{
      .robot = &robot, .controller = e.controller, .simulation = e.simulation, .fitness = e.fitness};
  sim::Episode episode(robot);
  Rng rng(42);
  std::vector<double> seconds;
  for (int i = 0; i < n; ++i) {
    const vm::Program program =
        vm::RandomProgram(e.controller.language, static_cast<std::size_t>(e.evolution.min_length),
                          static_cast<std::size_t>(e.evolution.max_length), rng);
    const auto start = std::chrono::steady_clock::now();
    eval::Evaluate(setup, episode, program);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return seconds;
}

VirtualClock::VirtualClock(int workers, JobModel model) : workers_(workers), model_(std::move(model)) {}

void VirtualClock::Submit(std::uint64_t id, const vm::Program& program) {
  eval::EvalOutcome job = model_(id, ProgramHash(program));
  job.id = id;
  waiting_.push_back(job);
  Dispatch();
}

eval::EvalOutcome VirtualClock::Receive() {
  std::pop_heap(running_.begin(), running_.end(), Later);
  eval::EvalOutcome out = running_.back().second;
  now_ = running_.back().first;
  running_.pop_back();
  Dispatch();
  return out;
}

// heap order: the earliest end first, then the lowest id
bool VirtualClock::Later(const Running& x, const Running& y) {
  return x.first != y.first ? x.first > y.first : x.second.id > y.second.id;
}

void VirtualClock::Dispatch() {
  while (!waiting_.empty() && static_cast<int>(running_.size()) < workers_) {
    const double length = waiting_.front().seconds;
    busy_ += length;
    running_.emplace_back(now_ + length, waiting_.front());
    std::push_heap(running_.begin(), running_.end(), Later);
    waiting_.pop_front();
  }
}

VirtualPlay PlayVirtual(const evo::EvolutionDef& def, const vm::ControllerDef& controller, std::uint64_t seed, int runs,
                        int workers, std::size_t cache_entries, bool side_by_side, const JobModel& model) {
  VirtualClock clock(workers, model);
  std::vector<std::unique_ptr<evo::Evolution>> evolutions;
  experiment::RunSet set(clock);
  for (int r = 0; r < runs; ++r) {
    evolutions.push_back(std::make_unique<evo::Evolution>(def, controller.language, evo::RunSeed(seed, r)));
    set.Add(*evolutions.back(), def.generations, controller, cache_entries);
  }
  VirtualPlay play;
  double last = 0.0;
  experiment::RunSet::Callbacks callbacks;
  callbacks.generation = [&](std::size_t lane, const evo::GenerationStats& s) {
    play.evaluations += s.evaluations;
    if (lane == 0) {
      if (s.generation > 0) play.generation_spans.push_back(clock.now() - last);
      last = clock.now();
    }
    return true;
  };
  set.Play(callbacks, side_by_side ? 0 : 1);
  play.makespan = clock.now();
  play.busy = clock.busy();
  return play;
}

CriticalPath PlayCriticalPath(evo::EvolutionDef def, const vm::ControllerDef& controller) {
  def.min_length = def.max_length = 1;
  const VirtualPlay play = PlayVirtual(def, controller, 1, 1, 1 << 30, 0, true,
                                       [](std::uint64_t id, const Hash128&) { return SyntheticJob(id, {1.0}); });
  CriticalPath path;
  for (double span : play.generation_spans) {
    path.evaluations += span;
    path.deepest = std::max(path.deepest, span);
  }
  const auto generations = static_cast<double>(play.generation_spans.size());
  path.evaluations /= generations;
  path.evaluations_per_generation = static_cast<double>(play.evaluations - def.population) / generations;
  return path;
}

}  // namespace sigel::bench
