#include "sigel/render/video_writer.h"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/render/offscreen_context.h"

namespace sigel::render {
namespace {

namespace fs = std::filesystem;

std::string Temp(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "sigel_video_writer_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

// a gradient that moves with the frame number
std::vector<std::uint8_t> Picture(int width, int height, int frame) {
  std::vector<std::uint8_t> rgb;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      rgb.push_back(static_cast<std::uint8_t>((x + 4 * frame) * 4));
      rgb.push_back(static_cast<std::uint8_t>(y * 4));
      rgb.push_back(128);
    }
  }
  return rgb;
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(VideoWriter, FormatComesFromTheExtension) {
  EXPECT_EQ(FormatOfPath("a/b.mp4"), VideoFormat::kMp4);
  EXPECT_EQ(FormatOfPath("b.GIF"), VideoFormat::kGif);
  EXPECT_EQ(FormatOfPath("b.png"), VideoFormat::kPng);
  EXPECT_THROW(FormatOfPath("b.avi"), InputError);
  EXPECT_NE(ErrorOf([] { FormatOfPath("walk.webm"); }).find("--out walk.webm: unknown format \".webm\""),
            std::string::npos);
}

TEST(VideoWriter, WritesEveryFormat) {
  for (const std::string name : {"w.mp4", "w.gif", "w.png"}) {
    const std::string path = Temp(name);
    fs::remove(path);
    VideoWriter writer(path, 32, 24, 10.0);
    for (int f = 0; f < 5; ++f) writer.Write(Picture(32, 24, f));
    writer.Finish();
    EXPECT_EQ(writer.frames(), name == "w.png" ? 1 : 5) << name;
    EXPECT_GT(fs::file_size(path), 100u) << name;
  }
}

TEST(VideoWriter, RefusesWhatTheFormatOrTheFolderCannotTake) {
  EXPECT_NE(
      ErrorOf([] { VideoWriter(Temp("odd.mp4"), 33, 24, 10.0); }).find("an MP4 (H.264, yuv420p) needs even sides"),
      std::string::npos);
  EXPECT_NE(ErrorOf([] { VideoWriter(Temp("fps.gif"), 32, 24, 0.0); }).find("--fps 0"), std::string::npos);
  const std::string missing = Temp("no/such/folder/w.mp4");
  EXPECT_NE(ErrorOf([&] { VideoWriter(missing, 32, 24, 10.0); }).find("does not exist"), std::string::npos);
  EXPECT_THROW(VideoWriter(Temp("odd.mp4"), 33, 24, 10.0), InputError);
}

TEST(VideoWriter, AFrameOfTheWrongSizeIsAnError) {
  VideoWriter writer(Temp("size.gif"), 32, 24, 10.0);
  EXPECT_THROW(writer.Write(Picture(16, 24, 0)), RenderError);
}

TEST(VideoWriter, FfmpegsOwnMessageExplainsItsFailure) {
  // a folder where the file should go: ffmpeg cannot open it for writing
  const std::string path = Temp("folder.mp4");
  fs::create_directories(path);
  const std::string message = ErrorOf([&] {
    VideoWriter writer(path, 32, 24, 10.0);
    for (int f = 0; f < 3; ++f) writer.Write(Picture(32, 24, f));
    writer.Finish();
  });
  EXPECT_NE(message.find("ffmpeg"), std::string::npos) << message;
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("Is a directory"), std::string::npos) << message;
}

TEST(VideoWriter, AnUnfinishedVideoLeavesNoFile) {
  const std::string path = Temp("unfinished.mp4");
  {
    VideoWriter writer(path, 32, 24, 10.0);
    writer.Write(Picture(32, 24, 0));
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(VideoWriter, WithoutFfmpegOnThePathTheErrorSaysHowToInstallIt) {
  const std::string saved = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  setenv("PATH", "/nonexistent", 1);
  const std::string message = ErrorOf([] { VideoWriter(Temp("none.mp4"), 32, 24, 10.0); });
  setenv("PATH", saved.c_str(), 1);
  EXPECT_NE(message.find("ffmpeg not found on PATH"), std::string::npos) << message;
  EXPECT_NE(message.find("apt install ffmpeg"), std::string::npos) << message;
}

}  // namespace
}  // namespace sigel::render
