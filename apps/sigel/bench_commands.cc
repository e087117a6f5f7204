// sigel bench: speed measurements printed as "key: value" lines, the headline figure last.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "bench/eval_workload.h"
#include "bench/vm_workload.h"
#include "sigel/common/error.h"
#include "sigel/common/hash.h"
#include "sigel/common/rng.h"
#include "sigel/config/experiment.h"
#include "sigel/eval/cached_evaluator.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/evo/tournament.h"
#include "sigel/experiment/output_folder.h"
#include "sigel/experiment/run_set.h"
#include "sigel/sim/episode.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/machine.h"
#include "sigel/vm/program_binary.h"
#include "sigel/vm/program_generator.h"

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

struct EvalBenchOptions {
  std::string robot = "quadruped";
  double seconds = 4.0;
  double duration = 10.0;
  std::uint64_t seed = 1;
};

// alternates full episodes and bare replays so that both see the same machine load
void BenchEval(const EvalBenchOptions& o) {
  using Clock = std::chrono::steady_clock;
  if (!(o.seconds > 0.0) || !(o.duration > 0.0)) throw InputError("--seconds and --duration must be positive");
  const bench::EvalWorkload w = bench::EvalWorkload::Make(o.robot, o.seed, 300, o.duration);
  sim::Episode episode(w.robot);
  const sim::DataPtr bare = sim::MakeData(w.robot.model());
  fmt::print("robot: {}, episodes of {} s simulated ({} steps), 300 random lines (seed {})\n", w.robot.name(),
             o.duration, w.steps, o.seed);
  double episode_wall = 0.0;
  double bare_wall = 0.0;
  std::int64_t episode_steps = 0;
  std::int64_t bare_steps = 0;
  while (episode_wall + bare_wall < o.seconds) {
    auto t0 = Clock::now();
    episode_steps += w.RunEpisode(episode);
    auto t1 = Clock::now();
    bare_steps += w.RunBare(*bare);
    auto t2 = Clock::now();
    episode_wall += std::chrono::duration<double>(t1 - t0).count();
    bare_wall += std::chrono::duration<double>(t2 - t1).count();
  }
  // the replay reproduces the episode's physics exactly
  const bool same = std::equal(bare->qpos, bare->qpos + w.robot.model().nq, episode.data().qpos);
  const double episode_rate = static_cast<double>(episode_steps) / episode_wall;
  const double bare_rate = static_cast<double>(bare_steps) / bare_wall;
  fmt::print("replay_matches_episode: {}\n", same ? "true" : "false");
  fmt::print("episode_steps_per_second: {:.0f}\n", episode_rate);
  fmt::print("bare_mj_step_steps_per_second: {:.0f}\n", bare_rate);
  fmt::print("ratio: {:.4f}\n", episode_rate / bare_rate);
}

struct EvolveBenchOptions {
  std::string robot = "quadruped";
  std::string experiment;  // instead of the built-in workload: its robot, controller, evolution, fitness
  int population = 100;
  int generations = 4;
  double duration = 2.0;
  int threads = 2;
  int repeats = 1;
  std::string cache = "off";  // off | on: threads compared; compare: the cache off and on
};

struct EvolveMeasurement {
  double wall = 0.0;
  double busy = 0.0;
  std::int64_t evaluations = 0;
  std::int64_t cache_hits = 0;
  std::string digest;
};

// the evolution the benchmark plays, and what each of its evaluations shares
struct EvolveWorkload {
  std::optional<sim::Robot> robot;
  eval::EvalSetup setup;
  evo::EvolutionDef evolution;
  std::string what;
};

// the paper's settings (lengths 100..1000, SIGEL's instruction weights) on a robot, or an
// experiment's with the bench's --population, --generations and --duration
void MakeWorkload(const EvolveBenchOptions& o, EvolveWorkload& w) {
  if (o.experiment.empty()) {
    sim::RobotDef robot_def;
    robot_def.model = o.robot;
    w.robot.emplace(sim::Robot::Load(robot_def));
    w.setup.controller.language = vm::Language::SigelWalking();
  } else {
    const config::Experiment e = config::LoadExperiment(o.experiment);
    w.robot.emplace(sim::Robot::Load(e.robot));
    w.setup.controller = e.controller;
    w.setup.fitness = e.fitness;
    w.evolution = e.evolution;
  }
  w.setup.robot = &*w.robot;
  w.setup.simulation.duration = o.duration;
  w.evolution.population = o.population;
  w.evolution.generations = o.generations;
  w.what = fmt::format(
      "{}, population {}, generation 0 + {} generations of {} tournaments, {} s episodes, programs of {}..{} lines",
      o.experiment.empty() ? w.robot->name() : o.experiment + " (" + w.robot->name() + ")", o.population, o.generations,
      evo::TournamentsPerGeneration(w.evolution), o.duration, w.evolution.min_length, w.evolution.max_length);
}

EvolveMeasurement MeasureEvolution(const EvolveWorkload& w, int threads, bool cache) {
  eval::ThreadEvaluator evaluator(w.setup, threads);
  eval::CachedEvaluator cached(evaluator, w.setup.controller, cache ? 200'000 : 0);
  evo::Evolution evolution(w.evolution, w.setup.controller.language, 1);
  EvolveMeasurement m;
  auto add = [&m](const evo::GenerationStats& s) {
    m.wall += s.wall_seconds;
    m.busy += s.busy_seconds;
    m.evaluations += s.evaluations;
  };
  add(evolution.EvaluatePopulation(cached));
  for (int g = 1; g <= w.evolution.generations; ++g) add(evolution.RunGeneration(cached));
  m.cache_hits = cached.hits();
  m.digest = evolution.Digest();
  return m;
}

// two configurations of the same evolution, alternating; identical results by construction
void BenchEvolve(const EvolveBenchOptions& o) {
  if (o.population < 4 || o.generations < 0 || !(o.duration > 0.0) || o.threads < 1 || o.repeats < 1) {
    throw InputError("bench evolve: --population >= 4, --generations >= 0, --duration > 0, --threads >= 1");
  }
  EvolveWorkload w;
  MakeWorkload(o, w);
  fmt::print("workload: {}\n", w.what);
  const bool compare_cache = o.cache == "compare";
  struct Config {
    int threads;
    bool cache;
    EvolveMeasurement total;
  };
  std::array<Config, 2> configs =
      compare_cache ? std::array<Config, 2>{Config{o.threads, false, {}}, Config{o.threads, true, {}}}
                    : std::array<Config, 2>{Config{1, o.cache == "on", {}}, Config{o.threads, o.cache == "on", {}}};
  for (int r = 0; r < o.repeats; ++r) {
    for (Config& c : configs) {
      const EvolveMeasurement m = MeasureEvolution(w, c.threads, c.cache);
      c.total.wall += m.wall;
      c.total.busy += m.busy;
      c.total.evaluations += m.evaluations;
      c.total.cache_hits += m.cache_hits;
      c.total.digest = m.digest;
    }
  }
  const EvolveMeasurement& a = configs[0].total;
  const EvolveMeasurement& b = configs[1].total;
  const double rate_a = static_cast<double>(a.evaluations) / a.wall;
  const double rate_b = static_cast<double>(b.evaluations) / b.wall;
  fmt::print("digests_equal: {}\n", a.digest == b.digest ? "true" : "false");
  fmt::print("evaluations: {}\n", b.evaluations);
  if (compare_cache) {
    fmt::print("cache_hits: {}\n", b.cache_hits);
    fmt::print("cache_hit_rate: {:.2f}%\n",
               100.0 * static_cast<double>(b.cache_hits) / static_cast<double>(b.evaluations));
    fmt::print("cache_off_evaluations_per_second: {:.2f}\n", rate_a);
    fmt::print("cache_on_evaluations_per_second: {:.2f}\n", rate_b);
    fmt::print("cache_speedup: {:.3f}\n", rate_b / rate_a);
    return;
  }
  fmt::print("threads_1_evaluations_per_second: {:.2f}\n", rate_a);
  fmt::print("threads_{}_evaluations_per_second: {:.2f}\n", o.threads, rate_b);
  fmt::print("outside_evaluation_share_threads_{}: {:.3f}%\n", o.threads, 100.0 * b.busy / b.wall);
  fmt::print("speedup: {:.3f}\n", rate_b / rate_a);
}

struct ScheduleBenchOptions {
  int population = 100;
  double tournaments = 0.5;
  int reproduction = 15;
  int mutation = 5;
  int crossover = 80;
  int generations = 2000;
  // the virtual machine room
  std::string experiment;
  int runs = 5;
  int workers = 0;        // 0: the critical path of one run (infinitely many workers, unit episodes)
  int sample = 30;        // episodes measured for the distribution of episode times
  double duration = 0.0;  // override of the experiment's episode length (s), 0 = as given
  bool check = false;     // also run the experiment for real on --workers threads
};

// a job of the virtual clock: (its id, its program's hash) -> its wall time and its result
using JobModel = std::function<eval::EvalOutcome(std::uint64_t id, const Hash128& program)>;

// the synthetic model: a fitness that is a fixed function of the job, and a wall time drawn
// from `samples` by the job
eval::EvalOutcome SyntheticJob(std::uint64_t id, const std::vector<double>& samples) {
  eval::EvalOutcome out;
  std::uint64_t s = id ^ 0x5eedULL;
  out.result.fitness = static_cast<double>(SplitMix64(s) % 1000) / 1000.0;
  out.result.steps = 1;
  s = id * 0x9e3779b97f4a7c15ULL;
  out.seconds = samples[SplitMix64(s) % samples.size()];
  return out;
}

Hash128 ProgramHash(const vm::Program& program) { return Hash128Of(vm::EncodeProgram(program)); }

// W workers on a virtual clock: a job starts when a worker is free, takes the time the model
// gives its program, and results come back in the order they finish, so that the real
// scheduler (evolution, run set, cache) plays as it would
class VirtualClock final : public eval::Evaluator {
 public:
  VirtualClock(int workers, JobModel model) : workers_(workers), model_(std::move(model)) {}
  void Submit(std::uint64_t id, const vm::Program& program) override {
    eval::EvalOutcome job = model_(id, ProgramHash(program));
    job.id = id;
    waiting_.push_back(job);
    Dispatch();
  }
  eval::EvalOutcome Receive() override {
    std::pop_heap(running_.begin(), running_.end(), Later);
    eval::EvalOutcome out = running_.back().second;
    now_ = running_.back().first;
    running_.pop_back();
    Dispatch();
    return out;
  }
  int workers() const override { return workers_; }
  double now() const { return now_; }
  double busy() const { return busy_; }

 private:
  using Running = std::pair<double, eval::EvalOutcome>;  // (end, job)
  // heap order: the earliest end first, then the lowest id
  static bool Later(const Running& x, const Running& y) {
    return x.first != y.first ? x.first > y.first : x.second.id > y.second.id;
  }
  void Dispatch() {
    while (!waiting_.empty() && static_cast<int>(running_.size()) < workers_) {
      const double length = waiting_.front().seconds;
      busy_ += length;
      running_.emplace_back(now_ + length, waiting_.front());
      std::push_heap(running_.begin(), running_.end(), Later);
      waiting_.pop_front();
    }
  }

  int workers_;
  JobModel model_;
  std::deque<eval::EvalOutcome> waiting_;
  std::vector<Running> running_;  // a min-heap by end
  double now_ = 0.0;
  double busy_ = 0.0;
};

struct VirtualPlay {
  double makespan = 0.0;
  double busy = 0.0;
  std::int64_t evaluations = 0;
  std::vector<double> generation_spans;  // of lane 0, generations 1..
};

// plays `runs` runs of `def` (seeds from `seed`) on the virtual clock, side by side or one after another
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

// wall seconds of `n` episodes of random programs of the experiment, measured one at a time
std::vector<double> MeasureEpisodes(const config::Experiment& e, const sim::Robot& robot, int n) {
  const eval::EvalSetup setup{&robot, e.controller, e.simulation, e.fitness};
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

// the local threads backend, keeping every evaluation's result and wall time by program
class RecordingEvaluator final : public eval::Evaluator {
 public:
  struct Seen {
    sim::EpisodeResult result;
    double seconds = 0.0;  // summed over its evaluations
    int count = 0;
  };
  RecordingEvaluator(const eval::EvalSetup& setup, int threads) : inner_(setup, threads) {}
  void Submit(std::uint64_t id, const vm::Program& program) override {
    programs_[id] = ProgramHash(program);
    inner_.Submit(id, program);
  }
  eval::EvalOutcome Receive() override {
    eval::EvalOutcome out = inner_.Receive();
    const auto it = programs_.find(out.id);
    Seen& seen = seen_[it->second];
    seen.result = out.result;
    seen.seconds += out.seconds;
    ++seen.count;
    programs_.erase(it);
    return out;
  }
  int workers() const override { return inner_.workers(); }
  const std::unordered_map<Hash128, Seen, Hash128Hasher>& seen() const { return seen_; }

 private:
  eval::ThreadEvaluator inner_;
  std::unordered_map<std::uint64_t, Hash128> programs_;
  std::unordered_map<Hash128, Seen, Hash128Hasher> seen_;
};

// runs the experiment for real, side by side on --workers threads (into a scratch folder), and
// replays it on the virtual clock with the wall time and result each program had for real: the
// same evolution, so the replay's makespan tests the clock's model of the scheduler itself
void CheckAgainstRealRun(const ScheduleBenchOptions& o, const config::Experiment& e, const sim::Robot& robot,
                         const evo::EvolutionDef& def, const vm::ControllerDef& controller, std::size_t cache_entries,
                         double predicted) {
  if (e.init.import_fraction > 0.0) {
    throw InputError("bench schedule --check: the experiment imports programs; the check plays random starts only");
  }
  config::Experiment real = e;
  real.runs = o.runs;
  real.evolution.generations = o.generations;
  const std::string dir = (std::filesystem::temp_directory_path() / fmt::format("sigel-bench-{}", ::getpid())).string();
  std::filesystem::remove_all(dir);
  RecordingEvaluator recording(eval::EvalSetup{&robot, e.controller, e.simulation, e.fitness}, o.workers);
  experiment::Observer silent;
  double measured = 0.0;
  {
    experiment::OutputFolder folder = experiment::OutputFolder::Create(dir, real, o.experiment, true);
    measured = folder.Run({o.workers, &recording}, silent).wall_seconds;
  }
  std::filesystem::remove_all(dir);
  int unknown = 0;
  double work = 0.0;
  for (const auto& [hash, seen] : recording.seen()) work += seen.seconds;
  const JobModel replayed = [&](std::uint64_t id, const Hash128& program) {
    eval::EvalOutcome out;
    const auto it = recording.seen().find(program);
    if (it == recording.seen().end()) {
      ++unknown;  // cannot happen while the replay is the same evolution
      return SyntheticJob(id, {0.0});
    }
    out.result = it->second.result;
    out.seconds = it->second.seconds / it->second.count;
    return out;
  };
  const VirtualPlay replay = PlayVirtual(def, controller, e.seed, o.runs, o.workers, cache_entries, true, replayed);
  fmt::print("side_by_side_measured_seconds: {:.2f} ({:+.1f}% from the prediction)\n", measured,
             100.0 * (measured - predicted) / predicted);
  fmt::print("evaluations_measured: {} programs, {:.2f} s of work on {} workers ({} not replayed)\n",
             recording.seen().size(), work, o.workers, unknown);
  fmt::print("replay_predicted_seconds: {:.2f} (the measured episode times on the virtual clock; measured {:+.1f}%)\n",
             replay.makespan, 100.0 * (measured - replay.makespan) / replay.makespan);
}

// The real scheduler (evolution, dependency schedule, run set, cache) on a virtual clock. Without
// --workers: one run, unit episodes, unlimited workers, so a generation takes its critical path
// (in evaluations); a lower bound of its time on P workers is max(critical path, work / P).
// With --workers W: --runs runs side by side against one after another, with episode times
// drawn from ones measured on the experiment's robot (unit times without --experiment).
void BenchSchedule(const ScheduleBenchOptions& o) {
  evo::EvolutionDef def;
  def.population = o.population;
  def.tournaments_per_generation = o.tournaments;
  def.reproduction = o.reproduction;
  def.mutation = o.mutation;
  def.crossover = o.crossover;
  vm::ControllerDef controller;
  std::size_t cache_entries = 0;
  std::optional<config::Experiment> e;
  if (!o.experiment.empty()) {
    e = config::LoadExperiment(o.experiment);
    if (o.duration > 0.0) e->simulation.duration = o.duration;
    def = e->evolution;
    controller = e->controller;
    cache_entries = static_cast<std::size_t>(e->cache_entries);
  }
  def.generations = o.generations;
  if (def.population < 4 || evo::TournamentsPerGeneration(def) < 1 || o.generations < 1 ||
      def.reproduction + def.mutation + def.crossover <= 0 || o.runs < 1 || o.workers < 0 || o.sample < 1) {
    throw InputError(
        "bench schedule: --population >= 4, at least one tournament, positive weights, --generations >= 1, "
        "--runs >= 1, --workers >= 0, --sample >= 1");
  }
  if (o.workers == 0) {
    // programs of one line and no cache: the schedule depends on fitness only, and every child
    // must be evaluated for the critical path to count it
    def.min_length = def.max_length = 1;
    const VirtualPlay play = PlayVirtual(def, controller, 1, 1, 1 << 30, 0, true,
                                         [](std::uint64_t id, const Hash128&) { return SyntheticJob(id, {1.0}); });
    double depth = 0.0;
    double deepest = 0.0;
    for (double span : play.generation_spans) {
      depth += span;
      deepest = std::max(deepest, span);
    }
    depth /= static_cast<double>(play.generation_spans.size());
    const double work =
        static_cast<double>(play.evaluations - def.population) / static_cast<double>(play.generation_spans.size());
    fmt::print("population {}, {} tournaments per generation, weights R/M/X {}/{}/{}, {} generations played\n",
               def.population, evo::TournamentsPerGeneration(def), def.reproduction, def.mutation, def.crossover,
               o.generations);
    fmt::print("evaluations_per_generation: {:.2f}\n", work);
    fmt::print("critical_path_evaluations: {:.2f} (deepest {:.0f})\n", depth, deepest);
    for (int p : {1, 2, 16, 100, 1000}) {
      fmt::print("workers_{}: generation >= {:.2f} evaluation times, speedup <= {:.1f}\n", p, std::max(depth, work / p),
                 work / std::max(depth, work / p));
    }
    fmt::print("max_speedup: {:.1f}\n", work / depth);
    return;
  }
  std::vector<double> samples{1.0};
  std::optional<sim::Robot> robot;
  if (e) {
    robot.emplace(sim::Robot::Load(e->robot));
    samples = MeasureEpisodes(*e, *robot, o.sample);
    const double mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(samples.size());
    fmt::print("episodes: {} of {} s measured, wall mean {:.4f} s, min {:.4f} s, max {:.4f} s\n", samples.size(),
               e->simulation.duration, mean, *std::min_element(samples.begin(), samples.end()),
               *std::max_element(samples.begin(), samples.end()));
  }
  // each job draws one measured time, as a fixed function of its id
  const JobModel synthetic = [&samples](std::uint64_t id, const Hash128&) { return SyntheticJob(id, samples); };
  fmt::print("workload: {} runs x {} generations, population {}, {} tournaments per generation, {} workers\n", o.runs,
             o.generations, def.population, evo::TournamentsPerGeneration(def), o.workers);
  const VirtualPlay alone = PlayVirtual(def, controller, 1, o.runs, o.workers, cache_entries, false, synthetic);
  const VirtualPlay together = PlayVirtual(def, controller, 1, o.runs, o.workers, cache_entries, true, synthetic);
  const auto utilisation = [&o](const VirtualPlay& p) { return p.busy / (o.workers * p.makespan); };
  fmt::print("one_after_another_predicted_seconds: {:.2f}\n", alone.makespan);
  fmt::print("side_by_side_predicted_seconds: {:.2f}\n", together.makespan);
  fmt::print("one_after_another_utilisation: {:.3f}\n", utilisation(alone));
  fmt::print("side_by_side_speedup: {:.3f}\n", alone.makespan / together.makespan);
  if (o.check && e) CheckAgainstRealRun(o, *e, *robot, def, controller, cache_entries, together.makespan);
  fmt::print("side_by_side_utilisation: {:.3f}\n", utilisation(together));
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

  auto eval_opts = std::make_shared<EvalBenchOptions>();
  CLI::App* eval_cmd = bench_cmd->add_subcommand(
      "eval", "full episodes against a bare mj_step loop replaying the same controls (last line: ratio)");
  eval_cmd->add_option("--robot", eval_opts->robot, "built-in robot or model path")->capture_default_str();
  eval_cmd->add_option("--seconds", eval_opts->seconds, "wall seconds to measure")->capture_default_str();
  eval_cmd->add_option("--duration", eval_opts->duration, "simulated seconds per episode")->capture_default_str();
  eval_cmd->add_option("--seed", eval_opts->seed, "seed of the random program")->capture_default_str();
  eval_cmd->callback([eval_opts] { BenchEval(*eval_opts); });

  auto evolve_opts = std::make_shared<EvolveBenchOptions>();
  CLI::App* evolve_cmd = bench_cmd->add_subcommand(
      "evolve", "evaluation throughput of an evolution on 1 thread and on N (last line: speedup)");
  evolve_cmd->add_option("--robot", evolve_opts->robot, "built-in robot or model path")->capture_default_str();
  evolve_cmd->add_option("--population", evolve_opts->population, "population size")->capture_default_str();
  evolve_cmd->add_option("--generations", evolve_opts->generations, "generations after the first")
      ->capture_default_str();
  evolve_cmd->add_option("--duration", evolve_opts->duration, "simulated seconds per episode")->capture_default_str();
  evolve_cmd->add_option("--threads", evolve_opts->threads, "threads to compare with 1")->capture_default_str();
  evolve_cmd->add_option("--repeats", evolve_opts->repeats, "alternating repetitions")->capture_default_str();
  evolve_cmd->add_option("--experiment", evolve_opts->experiment,
                         "take robot, controller, evolution and fitness from an experiment file");
  evolve_cmd
      ->add_option("--cache", evolve_opts->cache,
                   "evaluation cache: off or on (1 thread vs N), or compare (off vs on on N threads; last line: "
                   "cache_speedup)")
      ->check(CLI::IsMember({"off", "on", "compare"}))
      ->capture_default_str();
  evolve_cmd->callback([evolve_opts] { BenchEvolve(*evolve_opts); });

  auto sched = std::make_shared<ScheduleBenchOptions>();
  CLI::App* sched_cmd = bench_cmd->add_subcommand(
      "schedule", "how far one generation's dependency schedule can be parallelised (last line: max_speedup)");
  sched_cmd->add_option("--population", sched->population, "population size")->capture_default_str();
  sched_cmd->add_option("--tournaments", sched->tournaments, "tournaments per generation per slot")
      ->capture_default_str();
  sched_cmd->add_option("--reproduction", sched->reproduction, "operator weight")->capture_default_str();
  sched_cmd->add_option("--mutation", sched->mutation, "operator weight")->capture_default_str();
  sched_cmd->add_option("--crossover", sched->crossover, "operator weight")->capture_default_str();
  sched_cmd->add_option("--generations", sched->generations, "generations to play")->capture_default_str();
  sched_cmd->add_option("--experiment", sched->experiment,
                        "take population, tournaments, weights, lengths and the cache from an experiment, and "
                        "measure its episode times");
  sched_cmd->add_option("--runs", sched->runs, "runs played side by side (with --workers)")->capture_default_str();
  sched_cmd->add_option("--workers", sched->workers,
                        "simulate W workers: runs side by side vs one after another (last line: "
                        "side_by_side_utilisation)");
  sched_cmd->add_option("--sample", sched->sample, "episodes measured for the episode times")->capture_default_str();
  sched_cmd->add_option("--duration", sched->duration, "override: simulated seconds per episode");
  sched_cmd->add_flag("--check", sched->check, "also run the experiment for real on --workers threads");
  sched_cmd->callback([sched] { BenchSchedule(*sched); });
}

}  // namespace sigel::app
