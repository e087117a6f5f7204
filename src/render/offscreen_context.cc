#include "sigel/render/offscreen_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstring>
#include <mutex>
#include <string>

#include <fmt/format.h>

namespace sigel::render {

namespace {

constexpr const char* kPackages = "Debian: apt install libegl1 libegl-mesa0 libgl1-mesa-dri";

std::string EglErrorName(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return fmt::format("EGL error 0x{:x}", e);
  }
}

[[noreturn]] void Fail(const std::string& step) {
  throw RenderError(fmt::format("cannot render off screen: {} failed ({}); sigel renders through EGL on Mesa ({})",
                                step, EglErrorName(eglGetError()), kPackages));
}

bool HasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p != nullptr; p = std::strstr(p + n, name)) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// The EGL display is one per process, initialised on first use and never terminated: Mesa
// unloads its driver on eglTerminate, loading it again for every video costs time, and memory
// it leaves behind from the unloaded driver cannot be told apart by LeakSanitizer.
std::mutex display_mutex;
EGLDisplay the_display = EGL_NO_DISPLAY;

EGLDisplay Display() {
  const std::lock_guard lock(display_mutex);
  if (the_display != EGL_NO_DISPLAY) return the_display;
  // Mesa's surfaceless platform needs no display server; other EGL stacks get their default
  EGLDisplay d = EGL_NO_DISPLAY;
  if (HasExtension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_MESA_platform_surfaceless")) {
    d = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (d == EGL_NO_DISPLAY) d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d == EGL_NO_DISPLAY) Fail("eglGetPlatformDisplay (no EGL driver found)");
  EGLint major = 0;
  EGLint minor = 0;
  if (eglInitialize(d, &major, &minor) != EGL_TRUE) Fail("eglInitialize");
  the_display = d;
  return d;
}

// glGetString through EGL, so that nothing links libOpenGL only for a description
std::string GlString(GLenum name) {
  using GetString = const GLubyte* (*)(GLenum);
  const auto get = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"));
  const GLubyte* s = get != nullptr ? get(name) : nullptr;
  return s != nullptr ? reinterpret_cast<const char*>(s) : "?";
}

}  // namespace

OffscreenContext::OffscreenContext() {
  EGLDisplay display = Display();
  display_ = display;
  // surfaceless configs are pbuffer configs; MuJoCo draws into its own framebuffer object
  // clang-format off
  const EGLint config_attributes[] = {
      EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
      EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8,
      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
      EGL_NONE};
  // clang-format on
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
    Fail("eglChooseConfig (no RGBA8 + depth config for desktop OpenGL)");
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) Fail("eglBindAPI(EGL_OPENGL_API)");
  // MuJoCo 2.2 uses the fixed-function pipeline: a compatibility profile, not a core one
  const EGLint context_attributes[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                       EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) Fail("eglCreateContext (OpenGL compatibility profile)");
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    eglDestroyContext(display, context);
    Fail("eglMakeCurrent without a surface (EGL_KHR_surfaceless_context)");
  }
  context_ = context;
  description_ = fmt::format("{}, OpenGL {}, {}", GlString(GL_VENDOR), GlString(GL_VERSION), GlString(GL_RENDERER));
}

OffscreenContext::~OffscreenContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
}

}  // namespace sigel::render
