// sigel bench: speed measurements printed as "key: value" lines, the headline figure last.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "bench/eval_workload.h"
#include "bench/vm_workload.h"
#include "sigel/common/error.h"
#include "sigel/common/rng.h"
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
  std::unique_ptr<mjData, void (*)(mjData*)> bare(mj_makeData(&w.robot.model()), mj_deleteData);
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
    w.robot.emplace(sim::Robot::Load(robot_def, 0.002));
    w.setup.controller.language = vm::Language::SigelWalking();
  } else {
    const config::Experiment e = config::LoadExperiment(o.experiment);
    w.robot.emplace(sim::Robot::Load(e.robot, e.simulation.timestep));
    w.setup.controller = e.controller;
    w.setup.fitness = e.fitness;
    w.evolution = e.evolution;
  }
  w.setup.robot = &*w.robot;
  w.setup.simulation.timestep = w.robot->model().opt.timestep;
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
};

// How much one generation can be parallelised: with instant variation and evaluations of one time
// unit, the dependency schedule's critical path (in evaluations) against the work per generation.
// A lower bound of a generation's time on P workers is max(critical path, work / P).
void BenchSchedule(const ScheduleBenchOptions& o) {
  evo::EvolutionDef def;
  def.population = o.population;
  def.tournaments_per_generation = o.tournaments;
  def.reproduction = o.reproduction;
  def.mutation = o.mutation;
  def.crossover = o.crossover;
  if (def.population < 4 || evo::TournamentsPerGeneration(def) < 1 || o.generations < 1 ||
      o.reproduction + o.mutation + o.crossover <= 0) {
    throw InputError("bench schedule: --population >= 4, at least one tournament, positive weights");
  }
  Rng master(1);
  std::uint64_t next_id = 1;
  double depth_sum = 0.0;
  double work_sum = 0.0;
  int deepest = 0;
  for (int g = 0; g < o.generations; ++g) {
    std::vector<int> ready(static_cast<std::size_t>(def.population), 0);
    int work = 0;
    for (const evo::TournamentPlan& t : evo::DrawGeneration(def, master, next_id)) {
      int start = 0;
      for (int i = 0; i < t.player_count(); ++i)
        start = std::max(start, ready[static_cast<std::size_t>(t.players[static_cast<std::size_t>(i)])]);
      for (int i = 0; i < t.player_count(); ++i)
        ready[static_cast<std::size_t>(t.players[static_cast<std::size_t>(i)])] = start;
      // the losers' slots (any one per contest, for the depth) wait for their children
      if (t.op == evo::Operator::kMutation) {
        ready[static_cast<std::size_t>(t.players[1])] = start + 1;
        work += 1;
      } else if (t.op == evo::Operator::kCrossover) {
        ready[static_cast<std::size_t>(t.players[1])] = start + 1;
        ready[static_cast<std::size_t>(t.players[3])] = start + 1;
        work += 2;
      }
    }
    const int depth = *std::max_element(ready.begin(), ready.end());
    deepest = std::max(deepest, depth);
    depth_sum += depth;
    work_sum += work;
  }
  const double depth = depth_sum / o.generations;
  const double work = work_sum / o.generations;
  fmt::print("population {}, {} tournaments per generation, weights R/M/X {}/{}/{}, {} generations drawn\n",
             o.population, evo::TournamentsPerGeneration(def), o.reproduction, o.mutation, o.crossover, o.generations);
  fmt::print("evaluations_per_generation: {:.2f}\n", work);
  fmt::print("critical_path_evaluations: {:.2f} (deepest {})\n", depth, deepest);
  for (int p : {1, 2, 16, 100, 1000}) {
    fmt::print("workers_{}: generation >= {:.2f} evaluation times, speedup <= {:.1f}\n", p, std::max(depth, work / p),
               work / std::max(depth, work / p));
  }
  fmt::print("max_speedup: {:.1f}\n", work / depth);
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
  sched_cmd->add_option("--generations", sched->generations, "generations to draw")->capture_default_str();
  sched_cmd->callback([sched] { BenchSchedule(*sched); });
}

}  // namespace sigel::app
