// Encodes RGB frames into a file through Debian's `ffmpeg` program, fed on a pipe: H.264 MP4
// (yuv420p, +faststart, plays in browsers), an animated GIF (palettegen/paletteuse) or one PNG.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "sigel/common/enum_table.h"

namespace sigel::render {

// X(enumerator, name, which is also the file name's extension), in value order
#define SIGEL_VIDEO_FORMATS(X) \
  X(kMp4, "mp4")               \
  X(kGif, "gif")               \
  X(kPng, "png")

enum class VideoFormat { SIGEL_VIDEO_FORMATS(SIGEL_ENUMERATOR) };
inline constexpr auto kVideoFormats = SIGEL_ENUM_TABLE(VideoFormat, SIGEL_VIDEO_FORMATS);

constexpr std::string_view VideoFormatName(VideoFormat f) { return kVideoFormats.Name(f); }
// from the file name's extension (.mp4, .gif, .png, any case); throws InputError naming the file
VideoFormat FormatOfPath(const std::string& path);

// the ffmpeg program on PATH; throws RenderError saying how to install it
std::string FindFfmpeg();

class VideoWriter {
 public:
  // starts ffmpeg writing a temporary file beside `path`, which Finish renames over it (links
  // followed); throws InputError for a path CheckOutputPath refuses (a store's file, a
  // directory), a size the format cannot take (odd sides for MP4) or a folder that does not
  // exist, RenderError when ffmpeg cannot start. A PNG keeps the first frame written.
  VideoWriter(const std::string& path, int width, int height, double fps);
  // an unfinished writer stops ffmpeg and removes its temporary file; the target is untouched
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  VideoFormat format() const { return format_; }

  // one picture: width x height x 3 bytes, RGB, rows from the top; throws RenderError (with
  // ffmpeg's own message) if ffmpeg has gone
  void Write(std::span<const std::uint8_t> rgb);
  // closes the pipe, waits for ffmpeg and puts the file in place; throws RenderError with its
  // message if it failed
  void Finish();

  int frames() const { return frames_; }

 private:
  // ffmpeg's stderr, kept in a temporary file, for the error message
  std::string FfmpegMessage() const;
  int Wait();
  void RemoveTemporary();

  std::string path_;                // as given, for messages
  std::filesystem::path target_;    // where its links lead
  std::filesystem::path temporary_;  // what ffmpeg writes; empty once renamed or removed
  VideoFormat format_;
  int width_;
  int height_;
  int frames_ = 0;
  int pipe_ = -1;  // write end of ffmpeg's stdin
  int pid_ = -1;
  std::string log_;  // the temporary file with ffmpeg's stderr
};

}  // namespace sigel::render
