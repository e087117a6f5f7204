// sigel render: a video (MP4, GIF) or a picture (PNG) of one program walking a robot, or of the
// best individual of an output folder, drawn by MuJoCo's renderer (include/sigel/render/).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "apps/sigel/subject.h"
#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "sigel/config/experiment.h"
#include "sigel/experiment/experiment_check.h"
#include "sigel/render/video_renderer.h"
#include "sigel/render/video_writer.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"

namespace sigel::app {

namespace fs = std::filesystem;

namespace {

struct RenderOptions {
  SubjectOptions subject;
  std::optional<double> duration;
  std::string out;
  int width = 640;
  int height = 480;
  double fps = 30.0;
  std::string camera = "track";
  std::optional<double> time;
  bool no_overlay = false;
};

std::string Size(std::uintmax_t bytes) {
  if (bytes >= 1024 * 1024) return fmt::format("{:.1f} MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return fmt::format("{:.0f} kB", static_cast<double>(bytes) / 1024.0);
}

void Render(const RenderOptions& o) {
  std::string out = o.out;
  if (out.empty() && !o.subject.best && !o.subject.program.empty())
    throw InputError("--out FILE.mp4|.gif|.png is required");
  Subject subject = LoadSubject(o.subject, "render");
  config::Experiment& e = subject.experiment;
  if (out.empty()) out = (fs::path(o.subject.target) / "best.mp4").string();
  // before anything is simulated: never into a store's files, its links followed
  render::FormatOfPath(out);
  CheckOutputPath(out, "the video");
  // the stored fitness is comparable only over the episode it was measured on; Validate
  // refuses a duration out of range (0, -1 and nan included)
  if (o.duration) {
    e.simulation.duration = *o.duration;
    subject.stored_fitness.reset();
  }
  config::Validate(e, subject.source);

  render::VideoOptions options;
  options.width = o.width;
  options.height = o.height;
  options.fps = o.fps;
  options.camera = render::ParseCameraMode(o.camera);
  options.time = o.time;
  options.overlay = !o.no_overlay;
  // a progress line on a terminal only
  if (::isatty(STDERR_FILENO) != 0) {
    options.on_frame = [](int frame, int frames) {
      fmt::print(stderr, "\rframe {}/{}", frame, frames);
      if (frame == frames) fmt::print(stderr, "\r{:20}\r", "");
    };
  }

  const sim::Robot robot = sim::Robot::Load(e.robot);
  const vm::DecodedProgram decoded = vm::Decode(subject.program, e.controller);
  fmt::print("robot {}: {}, {} s simulated\n", robot.name(), subject.what, e.simulation.duration);
  PrintStart(experiment::RobotCheck::Of(robot));
  const render::VideoReport r = render::RenderVideo(robot, decoded, e.simulation, e.fitness, options, out);
  fmt::print("fitness ({}): {:.6f}{}\n", sim::FitnessName(e.fitness.function), r.episode.fitness,
             subject.stored_fitness ? fmt::format(" (stored: {:.6f})", *subject.stored_fitness) : "");
  fmt::print("distance: {:.4f} m\n", r.episode.distance);
  fmt::print("ended: {} after {} steps ({:.3f} s simulated)\n", sim::EndReasonName(r.episode.end_reason),
             r.episode.steps, r.episode.simulated_seconds);
  fmt::print("renderer: {}\n", r.renderer);
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(out, ec);
  if (r.format == render::VideoFormat::kPng) {
    fmt::print("wrote {}: {}x{}, t = {:.3f} s ({})\n", out, o.width, o.height, r.first_time, Size(ec ? 0 : bytes));
  } else {
    fmt::print("wrote {}: {} frames, {}x{}, {} fps, {:.2f} s ({})\n", out, r.frames, o.width, o.height, o.fps,
               r.frames / o.fps, Size(ec ? 0 : bytes));
  }
  fmt::print("drawn in {:.2f} s ({:.1f} frames/s), encoded in {:.2f} s more, episode {:.2f} s\n", r.draw_seconds,
             r.draw_seconds > 0.0 ? r.frames / r.draw_seconds : 0.0, r.encode_seconds, r.episode_seconds);
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "draw a program walking a robot (MuJoCo's renderer) into an MP4, GIF or PNG; docs/render.md");
  AddSubjectOptions(*cmd, o->subject, "render");
  cmd->add_option("--duration", o->duration, "simulated seconds (default: the experiment's)");
  cmd->add_option("--out", o->out, "FILE.mp4, FILE.gif or FILE.png (with --best default DIR/best.mp4)");
  cmd->add_option("--width", o->width, "pixels")->capture_default_str();
  cmd->add_option("--height", o->height, "pixels")->capture_default_str();
  cmd->add_option("--fps", o->fps, "frames per simulated second")->capture_default_str();
  cmd->add_option("--camera", o->camera, "track (follows the torso) or fixed (frames the start)")
      ->capture_default_str();
  cmd->add_option("--time", o->time, "PNG: the moment to draw, s (default: the middle of the episode)");
  cmd->add_flag("--no-overlay", o->no_overlay, "no time, distance and speed in the corner");
  cmd->callback([o] { Render(*o); });
}

}  // namespace sigel::app
