#include "sigel/render/video_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "sigel/render/frame_renderer.h"
#include "sigel/render/offscreen_context.h"
#include "sigel/sim/trajectory.h"

namespace sigel::render {

namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// one MuJoCo renderer and one llvmpipe (which uses every core) at a time
std::mutex one_video_at_a_time;

}  // namespace

VideoReport RenderVideo(const sim::Robot& robot, const vm::DecodedProgram& program, const sim::SimulationDef& sim,
                        const sim::FitnessDef& fitness, const VideoOptions& options, const std::string& out) {
  // every option is checked before the episode runs
  VideoReport report;
  report.format = FormatOfPath(out);
  if (!(options.fps > 0.0 && options.fps <= 240.0)) {
    throw InputError(fmt::format("--fps {}: must be in (0, 240]", options.fps));
  }
  // the episode is recorded at the frame rate before a frame is drawn: bound both
  if (options.fps * sim.duration > kMaxVideoFrames) {
    throw InputError(fmt::format("--duration {} s at --fps {} is {:.0f} frames; at most {:.0f} (lower either)",
                                 sim.duration, options.fps, options.fps * sim.duration, kMaxVideoFrames));
  }
  if (options.time) {
    if (report.format != VideoFormat::kPng) throw InputError("--time: chooses the moment of a PNG; --out is a video");
    if (!(*options.time >= 0.0 && *options.time <= sim.duration)) {
      throw InputError(fmt::format("--time {}: outside the episode's 0..{} s", *options.time, sim.duration));
    }
  }
  FindFfmpeg();

  const std::lock_guard lock(one_video_at_a_time);
  const OffscreenContext gl;
  report.renderer = gl.description();
  FrameRenderer renderer(robot, options.width, options.height);
  VideoWriter writer(out, options.width, options.height, options.fps);

  const Clock::time_point episode_start = Clock::now();
  sim::Episode episode(robot);
  sim::Trajectory recorded(robot, options.fps, false);
  report.episode = episode.Run(robot, program, sim, fitness, &recorded);
  report.episode_seconds = Since(episode_start);

  // the frames to show: a video's from t = 0 up to the end of the episode (N frames at F fps
  // last N/F s), or a PNG's one
  const std::vector<double>& times = recorded.frame_times();
  const std::size_t nq = recorded.qpos().size() / std::max<std::size_t>(times.size(), 1);
  const std::size_t mocap_size = recorded.mocap().size() / std::max<std::size_t>(times.size(), 1);
  std::size_t first = 0;
  std::size_t count = 1;
  if (report.format == VideoFormat::kPng) {
    const double t = options.time.value_or(0.5 * report.episode.simulated_seconds);
    for (std::size_t f = 0; f < times.size(); ++f) {
      if (std::abs(times[f] - t) < std::abs(times[first] - t)) first = f;
    }
  } else {
    const double end = report.episode.simulated_seconds - 0.5 / options.fps;
    while (count < times.size() && times[count] < end) ++count;
  }

  // the torso of every frame as drawn (from the recorded qpos), for the camera and the overlay
  auto pose = [&](std::size_t f) {
    renderer.SetPose(std::span(recorded.qpos()).subspan(f * nq, nq),
                     std::span(recorded.mocap()).subspan(f * mocap_size, mocap_size));
  };
  std::vector<double> torso(3 * times.size());
  for (std::size_t f = 0; f < times.size(); ++f) {
    pose(f);
    renderer.TorsoPosition(torso.data() + 3 * f);
  }
  pose(0);
  const CameraPath camera(options.camera, torso, times, renderer.RobotRadius(), torso[2] - renderer.RobotBottom(),
                          renderer.fovy());

  const Clock::time_point draw_start = Clock::now();
  double encoding = 0.0;
  for (std::size_t f = first; f < first + count; ++f) {
    pose(f);
    std::string labels;
    std::string values;
    if (options.overlay) {
      const double t = times[f] - times[0];
      const double distance = std::hypot(torso[3 * f] - torso[0], torso[3 * f + 1] - torso[1]);
      labels = "time\ndistance\nspeed";
      values = fmt::format("{:.2f} s\n{:.3f} m\n{:.3f} m/s", t, distance, t > 0.0 ? distance / t : 0.0);
    }
    renderer.Draw(camera.at(f), labels, values);
    const Clock::time_point encode_start = Clock::now();
    writer.Write(renderer.pixels());
    encoding += Since(encode_start);
    if (options.on_frame) options.on_frame(static_cast<int>(f - first + 1), static_cast<int>(count));
  }
  const Clock::time_point finish_start = Clock::now();
  writer.Finish();
  report.encode_seconds = encoding + Since(finish_start);
  report.draw_seconds = Since(draw_start) - report.encode_seconds;
  report.frames = writer.frames();
  report.first_time = times[first];
  report.last_time = times[first + count - 1];
  return report;
}

std::string RenderMp4(const sim::Robot& robot, const vm::DecodedProgram& program, const sim::SimulationDef& sim,
                      const sim::FitnessDef& fitness, const VideoOptions& options) {
  namespace fs = std::filesystem;
  std::string pattern = (fs::temp_directory_path() / "sigel-video-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) throw RenderError("cannot make a scratch folder for the video");
  const fs::path dir = pattern;
  // removed however the rendering ends
  struct Scratch {
    fs::path dir;
    ~Scratch() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } scratch{dir};
  const std::string file = (dir / "video.mp4").string();
  RenderVideo(robot, program, sim, fitness, options, file);
  return ReadTextFile(file, "video");
}

}  // namespace sigel::render
