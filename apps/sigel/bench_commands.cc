// sigel bench: speed measurements printed as "key: value" lines, the headline figure last.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "bench/eval_workload.h"
#include "bench/recording_evaluator.h"
#include "bench/virtual_clock.h"
#include "bench/vm_workload.h"
#include "sigel/common/error.h"
#include "sigel/common/hash.h"
#include "sigel/config/experiment.h"
#include "sigel/eval/cached_evaluator.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/evo/tournament.h"
#include "sigel/sim/episode.h"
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
    int threads = 1;
    bool cache = false;
    EvolveMeasurement total{};
  };
  std::array<Config, 2> configs =
      compare_cache ? std::array<Config, 2>{Config{.threads = o.threads, .cache = false},
                                            Config{.threads = o.threads, .cache = true}}
                    : std::array<Config, 2>{Config{.threads = 1, .cache = o.cache == "on"},
                                            Config{.threads = o.threads, .cache = o.cache == "on"}};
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

// runs the experiment for real, side by side on --workers threads, and replays it on the
// virtual clock with the wall time and result each program had for real (bench::CheckSchedule)
void PrintCheckAgainstRealRun(const ScheduleBenchOptions& o, config::Experiment real, const sim::Robot& robot,
                              double predicted) {
  real.runs = o.runs;
  real.evolution.generations = o.generations;
  const bench::ScheduleCheck c = bench::CheckSchedule(real, o.experiment, robot, o.workers);
  fmt::print("side_by_side_measured_seconds: {:.2f} ({:+.1f}% from the prediction)\n", c.measured_seconds,
             100.0 * (c.measured_seconds - predicted) / predicted);
  fmt::print("evaluations_measured: {} programs, {:.2f} s of work on {} workers ({} not replayed)\n", c.programs,
             c.work_seconds, o.workers, c.unknown);
  fmt::print("replay_predicted_seconds: {:.2f} (the measured episode times on the virtual clock; measured {:+.1f}%)\n",
             c.replay_seconds, 100.0 * (c.measured_seconds - c.replay_seconds) / c.replay_seconds);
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
    const bench::CriticalPath path = bench::PlayCriticalPath(def, controller);
    const double depth = path.evaluations;
    const double work = path.evaluations_per_generation;
    fmt::print("population {}, {} tournaments per generation, weights R/M/X {}/{}/{}, {} generations played\n",
               def.population, evo::TournamentsPerGeneration(def), def.reproduction, def.mutation, def.crossover,
               o.generations);
    fmt::print("evaluations_per_generation: {:.2f}\n", work);
    fmt::print("critical_path_evaluations: {:.2f} (deepest {:.0f})\n", depth, path.deepest);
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
    samples = bench::MeasureEpisodes(*e, *robot, o.sample);
    const double mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(samples.size());
    fmt::print("episodes: {} of {} s measured, wall mean {:.4f} s, min {:.4f} s, max {:.4f} s\n", samples.size(),
               e->simulation.duration, mean, *std::min_element(samples.begin(), samples.end()),
               *std::max_element(samples.begin(), samples.end()));
  }
  // each job draws one measured time, as a fixed function of its id
  const bench::JobModel synthetic = [&samples](std::uint64_t id, const Hash128&) {
    return bench::SyntheticJob(id, samples);
  };
  fmt::print("workload: {} runs x {} generations, population {}, {} tournaments per generation, {} workers\n", o.runs,
             o.generations, def.population, evo::TournamentsPerGeneration(def), o.workers);
  const bench::VirtualPlay alone =
      bench::PlayVirtual(def, controller, 1, o.runs, o.workers, cache_entries, false, synthetic);
  const bench::VirtualPlay together =
      bench::PlayVirtual(def, controller, 1, o.runs, o.workers, cache_entries, true, synthetic);
  const auto utilisation = [&o](const bench::VirtualPlay& p) { return p.busy / (o.workers * p.makespan); };
  fmt::print("one_after_another_predicted_seconds: {:.2f}\n", alone.makespan);
  fmt::print("side_by_side_predicted_seconds: {:.2f}\n", together.makespan);
  fmt::print("one_after_another_utilisation: {:.3f}\n", utilisation(alone));
  fmt::print("side_by_side_speedup: {:.3f}\n", alone.makespan / together.makespan);
  if (o.check && e) PrintCheckAgainstRealRun(o, *e, *robot, together.makespan);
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
