#include "sigel/render/video_writer.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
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
  // either side: yuv420p halves both
  EXPECT_NE(ErrorOf([] { VideoWriter(Temp("odd.mp4"), 32, 25, 10.0); })
                .find("--width 32 --height 25: an MP4 (H.264, yuv420p) needs even sides"),
            std::string::npos);
  // a GIF or PNG takes odd sides
  for (const char* name : {"odd.gif", "odd.png"}) {
    EXPECT_EQ(ErrorOf([&] { VideoWriter(Temp(name), 33, 25, 10.0); }), "") << name;
  }
}

TEST(VideoWriter, AFrameOfTheWrongSizeIsAnError) {
  VideoWriter writer(Temp("size.gif"), 32, 24, 10.0);
  EXPECT_THROW(writer.Write(Picture(16, 24, 0)), RenderError);
}

// runs `f` with PATH holding only a fake ffmpeg that prints `message` and fails
template <typename F>
void WithFailingFfmpeg(const std::string& message, F&& f) {
  const fs::path bin = fs::path(Temp("fake_bin"));
  fs::create_directories(bin);
  {
    std::ofstream script(bin / "ffmpeg");
    script << "#!/bin/sh\necho '" << message << "' >&2\nexit 1\n";
  }
  fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
  const std::string saved = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  setenv("PATH", bin.c_str(), 1);
  f();
  setenv("PATH", saved.c_str(), 1);
}

std::string Contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// the files of a folder sigel did not make (its temporary files are gone)
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(VideoWriter, FfmpegsOwnMessageExplainsItsFailureAndTheOldFileStays) {
  const fs::path dir = Temp("failing");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "walk.mp4").string();
  { std::ofstream(path) << "the user's old video"; }
  std::string message;
  WithFailingFfmpeg("fake ffmpeg: no encoder", [&] {
    message = ErrorOf([&] {
      VideoWriter writer(path, 32, 24, 10.0);
      for (int f = 0; f < 50; ++f) writer.Write(Picture(32, 24, f));
      writer.Finish();
    });
  });
  EXPECT_NE(message.find("ffmpeg"), std::string::npos) << message;
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("fake ffmpeg: no encoder"), std::string::npos) << message;
  EXPECT_EQ(Contents(path), "the user's old video");
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"walk.mp4"});
}

TEST(VideoWriter, NeverWritesOverAFolderOrAStoresFileAndFollowsLinks) {
  const fs::path dir = Temp("targets");
  fs::remove_all(dir);
  fs::create_directories(dir / "folder.mp4");
  // a failed render once deleted a folder named as its output
  const std::string folder = ErrorOf([&] { VideoWriter((dir / "folder.mp4").string(), 32, 24, 10.0); });
  EXPECT_NE(folder.find("folder.mp4: is a directory; give a file name"), std::string::npos) << folder;
  EXPECT_TRUE(fs::is_directory(dir / "folder.mp4"));

  // best.mp4 -> sigel.db once destroyed the database
  { std::ofstream(dir / "sigel.db") << "SQLite format 3" << '\0' << "the results"; }
  fs::create_symlink("sigel.db", dir / "best.mp4");
  const std::string link = ErrorOf([&] { VideoWriter((dir / "best.mp4").string(), 32, 24, 10.0); });
  EXPECT_NE(link.find("best.mp4: links to " + (fs::canonical(dir) / "sigel.db").string() +
                      ", a database or a store's file; sigel writes no output over it"),
            std::string::npos)
      << link;
  EXPECT_EQ(Contents((dir / "sigel.db").string()).substr(16), "the results");

  // a link to a video of the user's: the video is replaced, the link kept
  { std::ofstream(dir / "real.gif") << "old"; }
  fs::create_symlink("real.gif", dir / "linked.gif");
  VideoWriter writer((dir / "linked.gif").string(), 32, 24, 10.0);
  for (int f = 0; f < 3; ++f) writer.Write(Picture(32, 24, f));
  writer.Finish();
  EXPECT_TRUE(fs::is_symlink(dir / "linked.gif"));
  EXPECT_EQ(Contents((dir / "real.gif").string()).substr(0, 3), "GIF");
  EXPECT_EQ(Entries(dir), (std::vector<std::string>{"best.mp4", "folder.mp4", "linked.gif", "real.gif", "sigel.db"}));
}

TEST(VideoWriter, AnUnfinishedVideoLeavesNoFile) {
  const std::string path = Temp("unfinished.mp4");
  {
    VideoWriter writer(path, 32, 24, 10.0);
    writer.Write(Picture(32, 24, 0));
  }
  EXPECT_FALSE(fs::exists(path));
  for (const std::string& name : Entries(fs::path(path).parent_path())) {
    EXPECT_FALSE(name.starts_with(".unfinished.mp4.")) << name << ": a temporary file was left";
  }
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
