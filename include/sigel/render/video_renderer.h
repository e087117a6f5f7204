// A video of one episode: the real episode runs first (sim::Episode, recording a Trajectory,
// so its result is the one `sigel eval` gives), then every recorded frame is drawn with MuJoCo's
// renderer off screen (OffscreenContext, FrameRenderer) from a camera that follows the torso
// (CameraPath), with time, distance and speed in the corner, and encoded by ffmpeg
// (VideoWriter). `sigel render` and the dashboard's video.mp4 both call RenderVideo.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "sigel/render/camera_path.h"
#include "sigel/render/video_writer.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"

namespace sigel::render {

// the most frames one video (or the recording a PNG is taken from) may have: an hour at 30 fps
inline constexpr double kMaxVideoFrames = 108'000;

struct VideoOptions {
  int width = 640;  // pixels
  int height = 480;
  double fps = 30.0;  // frames per simulated second; the video plays in real time
  CameraMode camera = CameraMode::kTrack;
  // a PNG's moment, s of simulated time; default: the middle of the episode
  std::optional<double> time;
  bool overlay = true;  // time, distance, speed in the top left corner
  // called after each frame is drawn (frame, frames), e.g. for a progress line
  std::function<void(int, int)> on_frame;
};

struct VideoReport {
  sim::EpisodeResult episode;  // as sim::Episode::Run returns it without rendering
  VideoFormat format = VideoFormat::kMp4;
  int frames = 0;           // encoded (1 for a PNG)
  double first_time = 0.0;  // simulated time of the first and last frame, s
  double last_time = 0.0;
  double episode_seconds = 0.0;  // wall time of the episode, of drawing the frames, of encoding
  double draw_seconds = 0.0;
  double encode_seconds = 0.0;  // writing to ffmpeg and waiting for it to finish
  std::string renderer;         // OffscreenContext::description()
};

// `program` decoded for the robot's controller; writes `out` (.mp4, .gif or .png by its
// extension, replaced if it exists). Throws InputError for bad options (naming the option) and
// RenderError when EGL or ffmpeg is missing or fails. Renders one video at a time per process
// (a second caller waits); callable from any thread.
VideoReport RenderVideo(const sim::Robot& robot, const vm::DecodedProgram& program, const sim::SimulationDef& sim,
                        const sim::FitnessDef& fitness, const VideoOptions& options, const std::string& out);

// the same as an MP4 file's bytes, drawn into a scratch folder that is removed (the dashboard's
// video.mp4)
std::string RenderMp4(const sim::Robot& robot, const vm::DecodedProgram& program, const sim::SimulationDef& sim,
                      const sim::FitnessDef& fitness, const VideoOptions& options = {});

}  // namespace sigel::render
