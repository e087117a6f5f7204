// sigel robots, sigel convert, sigel eval, sigel check: the built-in robots (or one model in
// full), a SIGEL robot written as MJCF, one program evaluated on a robot, and an experiment file
// validated.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/sigel/commands.h"
#include "apps/sigel/experiment_overrides.h"
#include "apps/sigel/subject.h"
#include "sigel/common/error.h"
#include "sigel/common/json_text.h"
#include "sigel/common/text_file.h"
#include "sigel/config/experiment.h"
#include "sigel/experiment/experiment_check.h"
#include "sigel/experiment/output_folder.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/gait.h"
#include "sigel/sim/robot.h"
#include "sigel/sigel13/rrb_mjcf.h"
#include "sigel/sim/trajectory.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_text.h"

namespace sigel::app {

namespace {

struct EvalOptions {
  SubjectOptions subject;
  std::optional<double> duration;
  std::string fitness;
  bool json = false;
  std::string trajectory;
  double frame_rate = 30.0;
  bool trace = false;
  bool gait = false;
};

nlohmann::json GaitJson(const sim::Gait& g) {
  nlohmann::json limbs = nlohmann::json::array();
  for (const sim::LimbGait& l : g.limbs) {
    nlohmann::json joints = nlohmann::json::array();
    for (const sim::JointSwing& s : l.joints) {
      joints.push_back({{"name", s.name},
                        {s.angular ? "range_deg" : "range_m", s.range},
                        {"locked", s.locked},
                        {"command_span", s.command_span}});
    }
    limbs.push_back({{"name", l.name},
                     {"moves", l.moves},
                     {"driven", l.driven},
                     {"period", l.period},
                     {"ground_share", l.ground_share},
                     {"touchdowns", l.touchdowns},
                     {"joints", joints}});
  }
  return {{"seconds", g.seconds},       {"frames", g.frames},
          {"forward", g.forward},       {"sideways", g.sideways},
          {"height_min", g.height_min}, {"height_mean", g.height_mean},
          {"height_max", g.height_max}, {"pitch_range", g.pitch_range},
          {"roll_range", g.roll_range}, {"limbs", limbs}};
}

void Eval(const EvalOptions& o) {
  // without an experiment: every instruction allowed, the experiment defaults otherwise
  Subject subject = LoadSubject(o.subject, "eval");
  config::Experiment& e = subject.experiment;
  if (o.duration) {
    e.simulation.duration = *o.duration;  // Validate refuses 0 and below
    subject.stored_fitness.reset();
  }
  if (!o.fitness.empty()) {
    e.fitness.function = sim::ParseFitnessName(o.fitness);
    subject.stored_fitness.reset();
  }
  config::Validate(e, subject.source);
  if (!o.trajectory.empty()) CheckOutputPath(o.trajectory, "the trajectory");

  const sim::Robot robot = sim::Robot::Load(e.robot);
  const vm::DecodedProgram decoded = vm::Decode(subject.program, e.controller);
  sim::Episode episode(robot);
  std::unique_ptr<sim::Trajectory> trajectory;
  if (!o.trajectory.empty() || o.gait) {
    // frames are recorded at most once per step; a bound on the file and the memory it takes
    constexpr double kMaxFrames = 1e6;
    const double frames = std::min(o.frame_rate, 1.0 / e.robot.timestep) * e.simulation.duration;
    if (frames > kMaxFrames) {
      throw InputError(fmt::format("--frame-rate {} over {} s is {:.3g} trajectory frames; at most {:.0e}",
                                   o.frame_rate, e.simulation.duration, frames, kMaxFrames));
    }
    // and on the values kept: frames of a large model, or a trace of every step, fill memory first
    constexpr double kMaxValues = 5e7;  // 400 MB of doubles
    const mjModel& m = robot.model();
    const double per_frame = 8.0 * (m.nbody - 1) + m.nq + 7.0 * m.nmocap;
    const double steps = e.simulation.duration / e.robot.timestep;
    const double values =
        frames * per_frame +
        (o.trace ? steps * static_cast<double>(robot.channels().size() + robot.actuators().size() + 1) : 0.0);
    if (values > kMaxValues) {
      throw InputError(fmt::format(
          "--frame-rate {} over {} s{} on {} is {:.3g} values to keep; at most {:.0e} (lower --frame-rate or "
          "--duration)",
          o.frame_rate, e.simulation.duration, o.trace ? " with --trace" : "", robot.name(), values, kMaxValues));
    }
    trajectory = std::make_unique<sim::Trajectory>(robot, o.frame_rate, o.trace);
  }
  const auto start = std::chrono::steady_clock::now();
  const sim::EpisodeResult r = episode.Run(robot, decoded, e.simulation, e.fitness, trajectory.get());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.trajectory.empty()) trajectory->WriteJson(o.trajectory);
  std::optional<sim::Gait> gait;
  if (o.gait) gait = sim::DescribeGait(robot, *trajectory);
  if (o.json) {
    nlohmann::json j = {{"robot", robot.name()},
                        {"fitness_function", sim::FitnessName(e.fitness.function)},
                        {"fitness", r.fitness},
                        {"distance", r.distance},
                        {"end_reason", sim::EndReasonName(r.end_reason)},
                        {"steps", r.steps},
                        {"simulated_seconds", r.simulated_seconds},
                        {"wall_seconds", wall}};
    if (!o.subject.best) j["program"] = o.subject.program;
    if (o.subject.best) {
      j["best"] = {{"folder", o.subject.target},
                   {"run", subject.run},
                   {"generation", subject.generation},
                   {"individual", subject.individual}};
    }
    if (subject.stored_fitness) j["stored_fitness"] = *subject.stored_fitness;
    if (gait) j["gait"] = GaitJson(*gait);
    fmt::print("{}\n", JsonText(j));
    return;
  }
  fmt::print("robot {}: {}, {} s simulated in steps of {} s\n", robot.name(), subject.what, e.simulation.duration,
             e.robot.timestep);
  PrintStart(experiment::RobotCheck::Of(robot));
  fmt::print("fitness ({}): {:.6f}{}\n", sim::FitnessName(e.fitness.function), r.fitness,
             subject.stored_fitness ? fmt::format(" (stored: {:.6f})", *subject.stored_fitness) : "");
  fmt::print("distance: {:.4f} m\n", r.distance);
  fmt::print("ended: {} after {} steps ({:.3f} s simulated)\n", sim::EndReasonName(r.end_reason), r.steps,
             r.simulated_seconds);
  fmt::print("wall: {:.3f} s ({:.0f} steps/s)\n", wall, static_cast<double>(r.steps) / wall);
  if (!o.trajectory.empty()) fmt::print("trajectory: {} ({} frames)\n", o.trajectory, trajectory->frames());
  if (gait) fmt::print("{}", sim::FormatGait(*gait));
}

// one robot in full: its drives and sensor channels in the numbering MOVE and SENSE select by
void DescribeRobot(const std::string& model, double timestep) {
  sim::RobotDef def;
  def.model = model;
  def.timestep = timestep;
  const sim::Robot robot = sim::Robot::Load(def);
  const mjModel& m = robot.model();
  fmt::print("{} ({})\n", robot.name(), robot.path());
  fmt::print("  bodies: {} (torso: {}), mass {:.4g} kg\n", m.nbody - 1, mj_id2name(&m, mjOBJ_BODY, robot.torso()),
             robot.mass());
  fmt::print("  actuators (MOVE): {}\n", robot.actuators().size());
  for (std::size_t i = 0; i < robot.actuators().size(); ++i) {
    const sim::ActuatorInfo& a = robot.actuators()[i];
    const char* joint = a.joint >= 0 ? mj_id2name(&m, mjOBJ_JOINT, a.joint) : nullptr;
    fmt::print("    {:3}  {}{}\n", i, a.name, joint != nullptr ? fmt::format(" (joint {})", joint) : "");
  }
  fmt::print("  sensor channels (SENSE): {}\n", robot.channels().size());
  for (std::size_t i = 0; i < robot.channels().size(); ++i) fmt::print("    {:3}  {}\n", i, robot.channels()[i].name);
  PrintStart(experiment::RobotCheck::Of(robot));
}

struct ConvertOptions {
  std::string rrb;
  std::string out;
};

void Convert(const ConvertOptions& o) {
  if (!sigel13::IsRrbPath(o.rrb)) throw InputError(fmt::format("{}: sigel convert reads SIGEL 1.3 robots (.rrb)", o.rrb));
  CheckInputFile(o.rrb, "SIGEL robot");
  const sigel13::RrbMjcf converted = sigel13::ReadRrbAsMjcf(o.rrb);
  // never over the robot itself or one of its meshes
  std::error_code ec;
  const std::filesystem::path out = std::filesystem::weakly_canonical(o.out, ec);
  for (const std::string& source : converted.sources) {
    if (!ec && std::filesystem::weakly_canonical(source, ec) == out) {
      throw InputError(fmt::format("--out {}: is {} being converted; choose another file", o.out,
                                   source == converted.sources.front() ? "the robot" : "a mesh of the robot"));
    }
  }
  CheckOutputPath(o.out, "the MJCF file");
  // what MuJoCo makes of it, before anything is written
  sim::RobotDef def;
  def.model = o.rrb;
  def.settle_time = 0.0;
  const sim::Robot robot = sim::Robot::Load(def);
  WriteTextFile(o.out, converted.xml);
  fmt::print("{}: {} bodies, {} actuators, {} sensor channels, mass {:.4g} kg -> {}\n", o.rrb, robot.model().nbody - 1,
             robot.actuators().size(), robot.channels().size(), robot.mass(), o.out);
  for (const std::string& n : converted.not_reproduced) fmt::print("  not reproduced: {}\n", n);
}

void ListRobots() {
  for (const std::string& name : sim::BuiltinRobotNames()) {
    sim::RobotDef def;
    def.model = name;
    const sim::Robot plain = sim::Robot::Load(def);
    def.sense_orientation = true;
    def.sense_contacts = true;
    const sim::Robot full = sim::Robot::Load(def);
    const mjModel& m = plain.model();
    fmt::print("{}\n", name);
    fmt::print("  bodies: {} (torso: {})\n", m.nbody - 1, mj_id2name(&m, mjOBJ_BODY, plain.torso()));
    fmt::print("  joints: {} hinges/slides\n", plain.channels().size());
    fmt::print("  actuators: {}\n", plain.actuators().size());
    fmt::print("  sensor channels: {} joint angles, {} with orientation and foot contacts\n", plain.channels().size(),
               full.channels().size());
    fmt::print("  mass: {:.3f} kg\n", plain.mass());
    PrintStart(experiment::RobotCheck::Of(plain));
  }
}

void CheckExperiment(const std::string& path, const ExperimentOverrides& overrides) {
  const experiment::ExperimentCheck c = experiment::Check(overrides.Load(path));
  fmt::print("{}: ok: {}\n", path, c.Summary());
  PrintStart(c.robot);
  if (c.imports > 0) {
    fmt::print("  init.import: {} program(s) from {}, {} of the population\n", c.imports, c.import_from,
               c.imported_population);
  }
}

}  // namespace

void PrintStart(const experiment::RobotCheck& robot) {
  for (const std::string& n : robot.not_reproduced) fmt::print("  not reproduced: {}\n", n);
  fmt::print("  start: {}\n", robot.start);
  std::fflush(stdout);
  if (robot.settle_warning) fmt::print(stderr, "sigel: warning: robot {}: {}\n", robot.name, robot.start);
}

void AddSimCommands(CLI::App& app) {
  auto robots = std::make_shared<std::pair<std::string, double>>("", sim::kDefaultTimestep);
  CLI::App* robots_cmd =
      app.add_subcommand("robots", "list the built-in robots, or describe one model (--model) with its numbering");
  robots_cmd->add_option("--model", robots->first, "a built-in name or an MJCF, URDF or SIGEL .rrb file");
  robots_cmd->add_option("--timestep", robots->second, "physics step for the settle, s")->capture_default_str();
  robots_cmd->callback([robots] {
    if (robots->first.empty()) {
      ListRobots();
    } else {
      DescribeRobot(robots->first, robots->second);
    }
  });

  auto convert = std::make_shared<ConvertOptions>();
  CLI::App* convert_cmd =
      app.add_subcommand("convert", "write a SIGEL 1.3 robot (.rrb with its .wrl meshes) as MJCF; docs/sigel13.md");
  convert_cmd->add_option("rrb", convert->rrb, "the .rrb file")->required();
  convert_cmd->add_option("--out", convert->out, "the MJCF file to write")->required();
  convert_cmd->callback([convert] { Convert(*convert); });

  auto eval = std::make_shared<EvalOptions>();
  CLI::App* eval_cmd = app.add_subcommand("eval", "evaluate one program on a robot");
  AddSubjectOptions(*eval_cmd, eval->subject, "evaluate");
  eval_cmd->add_option("--duration", eval->duration, "simulated seconds (default: the experiment's)");
  eval_cmd->add_option("--fitness", eval->fitness, sim::kFitnessFunctions.Join(", ", " or "));
  eval_cmd->add_flag("--json", eval->json, "print one JSON object");
  eval_cmd->add_option("--trajectory", eval->trajectory, "write body poses (JSON) to this file");
  eval_cmd->add_option("--frame-rate", eval->frame_rate, "trajectory frames per simulated second, in (0, 1000]")
      ->check(CLI::Range(1e-3, 1000.0))
      ->capture_default_str();
  eval_cmd->add_flag("--trace", eval->trace, "also write every step's sensor readings and controls");
  eval_cmd->add_flag("--gait", eval->gait,
                     "describe the gait: per limb, how far its joints swing, how often, and its share on the ground");
  eval_cmd->callback([eval] { Eval(*eval); });

  auto check_path = std::make_shared<std::string>();
  auto check_overrides = std::make_shared<ExperimentOverrides>();
  CLI::App* check_cmd = app.add_subcommand(
      "check", "validate an experiment file, with the overrides sigel run would take (and load its robot)");
  check_cmd->add_option("experiment", *check_path, "experiment file")->required();
  check_overrides->AddTo(*check_cmd);
  check_cmd->callback([check_path, check_overrides] { CheckExperiment(*check_path, *check_overrides); });
}

}  // namespace sigel::app
