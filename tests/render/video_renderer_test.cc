#include "sigel/render/video_renderer.h"

#include <cstring>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/sim/episode.h"
#include "tests/render/render_test_util.h"

namespace sigel::render {
namespace {

namespace fs = std::filesystem;
using testing::RenderTest;

std::string Temp(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "sigel_video_renderer_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

bool SameBits(const sim::EpisodeResult& a, const sim::EpisodeResult& b) {
  return std::memcmp(&a.fitness, &b.fitness, sizeof(double)) == 0 &&
         std::memcmp(&a.distance, &b.distance, sizeof(double)) == 0 && a.steps == b.steps &&
         a.end_reason == b.end_reason;
}

class VideoRendererTest : public RenderTest {
 protected:
  const sim::Robot robot_ = testing::LoadBuiltin("quadruped");
  const vm::DecodedProgram program_ = testing::Oscillator();
  sim::SimulationDef sim_{.duration = 2.0};
  VideoOptions small_;

  VideoRendererTest() {
    small_.width = 64;
    small_.height = 48;
    small_.fps = 10.0;
  }
};

TEST_F(VideoRendererTest, RenderingLeavesTheEpisodeResultAsSigelEvalHasIt) {
  sim::Episode episode(robot_);
  const sim::EpisodeResult plain = episode.Run(robot_, program_, sim_, sim::FitnessDef{});
  ASSERT_GT(plain.fitness, 0.0);
  for (const std::string name : {"same.gif", "same.png"}) {
    const VideoReport r = RenderVideo(robot_, program_, sim_, sim::FitnessDef{}, small_, Temp(name));
    EXPECT_TRUE(SameBits(r.episode, plain)) << name << ": " << r.episode.fitness << " vs " << plain.fitness;
  }
}

TEST_F(VideoRendererTest, AVideoHasOneFramePerPeriodOfTheEpisode) {
  int calls = 0;
  small_.on_frame = [&](int frame, int frames) {
    EXPECT_EQ(frame, ++calls);
    EXPECT_EQ(frames, 20);
  };
  const std::string path = Temp("walk.mp4");
  const VideoReport r = RenderVideo(robot_, program_, sim_, sim::FitnessDef{}, small_, path);
  EXPECT_EQ(r.format, VideoFormat::kMp4);
  EXPECT_EQ(r.frames, 20);  // 2 s at 10 fps: t = 0, 0.1, ..., 1.9
  EXPECT_EQ(calls, 20);
  EXPECT_EQ(r.first_time, 0.0);
  EXPECT_NEAR(r.last_time, 1.9, 1e-9);
  EXPECT_GT(fs::file_size(path), 1000u);
  EXPECT_NE(r.renderer.find("OpenGL"), std::string::npos) << r.renderer;
}

TEST_F(VideoRendererTest, APngShowsTheMiddleOfTheEpisodeOrTheTimeAsked) {
  const VideoReport middle = RenderVideo(robot_, program_, sim_, sim::FitnessDef{}, small_, Temp("middle.png"));
  EXPECT_EQ(middle.frames, 1);
  EXPECT_NEAR(middle.first_time, 1.0, 1e-9);
  small_.time = 0.3;
  const VideoReport asked = RenderVideo(robot_, program_, sim_, sim::FitnessDef{}, small_, Temp("asked.png"));
  EXPECT_NEAR(asked.first_time, 0.3, 1e-9);
}

TEST_F(VideoRendererTest, BadOptionsAreRefusedNamingTheOption) {
  auto error = [&](VideoOptions o, const std::string& out) {
    try {
      RenderVideo(robot_, program_, sim_, sim::FitnessDef{}, o, Temp(out));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  VideoOptions o = small_;
  EXPECT_NE(error(o, "walk.avi").find("--out"), std::string::npos);
  o.fps = -1.0;
  EXPECT_NE(error(o, "walk.mp4").find("--fps -1"), std::string::npos);
  o = small_;
  o.time = 1.0;
  EXPECT_NE(error(o, "walk.mp4").find("--time"), std::string::npos);
  o.time = 5.0;
  EXPECT_NE(error(o, "late.png").find("--time 5: outside the episode's 0..2 s"), std::string::npos);
  o = small_;
  o.width = 63;
  EXPECT_NE(error(o, "odd.mp4").find("--width 63"), std::string::npos);
  o.width = 5;
  EXPECT_NE(error(o, "tiny.gif").find("--width 5"), std::string::npos);
}

}  // namespace
}  // namespace sigel::render
