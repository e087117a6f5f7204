// An OpenGL context without a window or display: EGL on Mesa's surfaceless platform (llvmpipe
// in software where there is no GPU), current on the thread that made it, for MuJoCo's renderer
// to draw into its offscreen framebuffer. One per render; it is not shared between threads.
#pragma once

#include <stdexcept>
#include <string>

namespace sigel::render {

// the machine cannot render or encode (no EGL driver, no ffmpeg): what() says what is missing
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OffscreenContext {
 public:
  // a compatibility-profile desktop OpenGL context, made current on this thread; throws
  // RenderError naming the EGL step that failed and the packages that provide it
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  // "Mesa Project, OpenGL 4.5 (Compatibility Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& description() const { return description_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
};

}  // namespace sigel::render
