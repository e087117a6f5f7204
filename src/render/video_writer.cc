#include "sigel/render/video_writer.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "sigel/render/offscreen_context.h"

extern char** environ;  // NOLINT: POSIX, for posix_spawn

namespace sigel::render {

namespace fs = std::filesystem;

VideoFormat FormatOfPath(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!ext.empty()) {
    if (const auto f = kVideoFormats.Parse(std::string_view(ext).substr(1))) return *f;  // after the '.'
  }
  throw InputError(fmt::format("--out {}: unknown format \"{}\"; the file name must end in .{}", path, ext,
                               kVideoFormats.Join(", .", " or .")));
}

std::string FindFfmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / "ffmpeg";
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw RenderError(
      "ffmpeg not found on PATH: sigel render encodes MP4, GIF and PNG through the ffmpeg program (Debian: apt "
      "install ffmpeg)");
}

namespace {

std::vector<std::string> FfmpegArguments(const std::string& ffmpeg, VideoFormat format, int width, int height,
                                         double fps, const std::string& path) {
  std::vector<std::string> a = {ffmpeg,
                                "-hide_banner",
                                "-loglevel",
                                "error",
                                "-y",
                                "-f",
                                "rawvideo",
                                "-pix_fmt",
                                "rgb24",
                                "-video_size",
                                fmt::format("{}x{}", width, height),
                                "-framerate",
                                fmt::format("{}", fps),
                                "-i",
                                "pipe:0"};
  switch (format) {
    case VideoFormat::kMp4:
      // H.264 in yuv420p plays everywhere, browsers included; the index up front lets it stream
      a.insert(a.end(), {"-c:v", "libx264", "-preset", "medium", "-crf", "20", "-pix_fmt", "yuv420p", "-movflags",
                         "+faststart", "-f", "mp4"});
      break;
    case VideoFormat::kGif:
      // one palette for the whole clip, made from what changes between frames
      a.insert(a.end(), {"-vf",
                         "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=4:"
                         "diff_mode=rectangle",
                         "-loop", "0", "-f", "gif"});
      break;
    case VideoFormat::kPng:
      a.insert(a.end(), {"-frames:v", "1", "-update", "1", "-c:v", "png", "-f", "image2"});
      break;
  }
  // file: keeps a name with a colon or a leading dash from being read as a protocol or option
  a.push_back("file:" + path);
  return a;
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path), format_(FormatOfPath(path)), width_(width), height_(height) {
  if (format_ == VideoFormat::kMp4 && (width % 2 != 0 || height % 2 != 0)) {
    throw InputError(fmt::format("--width {} --height {}: an MP4 (H.264, yuv420p) needs even sides", width, height));
  }
  if (!(fps > 0.0 && fps <= 240.0)) throw InputError(fmt::format("--fps {}: must be in (0, 240]", fps));
  CheckOutputPath(path, "the video");
  target_ = ResolveOutputPath(path);
  const fs::path folder = target_.parent_path();
  if (!fs::is_directory(folder)) {
    throw InputError(fmt::format("--out {}: the folder {} does not exist", path, folder.string()));
  }
  const std::string ffmpeg = FindFfmpeg();

  std::string log = (fs::temp_directory_path() / "sigel-ffmpeg-XXXXXX").string();
  const int log_fd = ::mkstemp(log.data());
  if (log_fd < 0) throw RenderError(fmt::format("cannot make a temporary file for ffmpeg: {}", std::strerror(errno)));
  log_ = log;
  // ffmpeg writes a file of sigel's own, renamed over the target once complete, so a failed
  // render leaves what was there; a constructor that throws runs no destructor: clean up here
  const auto give_up = [this, log_fd] {
    ::close(log_fd);
    RemoveTemporary();
    std::remove(log_.c_str());
  };
  try {
    temporary_ = CreateTemporaryBeside(target_, path);
  } catch (...) {
    give_up();
    throw;
  }
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    const int error = errno;
    give_up();
    throw RenderError(fmt::format("cannot make a pipe to ffmpeg: {}", std::strerror(error)));
  }

  const std::vector<std::string> args = FfmpegArguments(ffmpeg, format_, width, height, fps, temporary_.string());
  std::vector<char*> argv;
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawned != 0) {
    ::close(fds[1]);
    give_up();
    throw RenderError(fmt::format("cannot start {}: {}", ffmpeg, std::strerror(spawned)));
  }
  ::close(log_fd);
  pipe_ = fds[1];
  pid_ = pid;
}

VideoWriter::~VideoWriter() {
  if (pid_ > 0) {
    if (pipe_ >= 0) ::close(pipe_);
    ::kill(pid_, SIGKILL);
    Wait();
  }
  RemoveTemporary();
  if (!log_.empty()) std::remove(log_.c_str());
}

void VideoWriter::RemoveTemporary() {
  if (temporary_.empty()) return;
  std::error_code ignored;
  fs::remove(temporary_, ignored);
  temporary_.clear();
}

std::string VideoWriter::FfmpegMessage() const {
  std::ifstream in(log_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  // the last lines say what went wrong
  constexpr std::size_t kTail = 1500;
  if (text.size() > kTail) text = "..." + text.substr(text.size() - kTail);
  return text.empty() ? "(ffmpeg printed nothing)" : text;
}

int VideoWriter::Wait() {
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) {
      status = -1;
      break;
    }
  }
  pid_ = -1;
  if (status == -1) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

void VideoWriter::Write(std::span<const std::uint8_t> rgb) {
  const auto expected = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3;
  if (rgb.size() != expected) {
    throw RenderError(
        fmt::format("a frame of {} bytes for a {}x{} video ({} bytes)", rgb.size(), width_, height_, expected));
  }
  if (pipe_ < 0) throw RenderError(path_ + ": the video is already finished");
  // ffmpeg stops reading after a PNG's one frame
  if (format_ == VideoFormat::kPng && frames_ > 0) return;
  // a pipe whose reader died raises SIGPIPE, which would end the whole process: block it on
  // this thread, see EPIPE instead, and take the pending signal away again
  sigset_t pipe_signal;
  sigset_t old_mask;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old_mask);
  std::size_t done = 0;
  int error = 0;
  while (done < rgb.size()) {
    const ssize_t n = ::write(pipe_, rgb.data() + done, rgb.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (error == EPIPE) {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE) == 1) {
      const timespec now = {0, 0};
      sigtimedwait(&pipe_signal, nullptr, &now);
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  if (error != 0) {
    ::close(pipe_);
    pipe_ = -1;
    const int status = Wait();
    RemoveTemporary();
    throw RenderError(fmt::format("ffmpeg stopped while writing {} (exit status {}, {}): {}", path_, status,
                                  std::strerror(error), FfmpegMessage()));
  }
  ++frames_;
}

void VideoWriter::Finish() {
  if (pid_ <= 0) throw RenderError(path_ + ": the video is already finished");
  ::close(pipe_);
  pipe_ = -1;
  const int status = Wait();
  if (status != 0) {
    RemoveTemporary();
    throw RenderError(fmt::format("ffmpeg could not write {} (exit status {}): {}", path_, status, FfmpegMessage()));
  }
  if (frames_ == 0) {
    RemoveTemporary();
    throw RenderError(path_ + ": no frame to write");
  }
  std::error_code error;
  fs::rename(temporary_, target_, error);
  if (error) {
    RemoveTemporary();
    throw RenderError(fmt::format("{}: cannot write: {}", path_, error.message()));
  }
  temporary_.clear();
}

}  // namespace sigel::render
