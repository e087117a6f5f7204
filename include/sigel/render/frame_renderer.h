// Draws a robot's pose with MuJoCo's own renderer (mjv_updateScene, mjr_render, mjr_overlay)
// into an offscreen framebuffer and reads the pixels back, so that every geom, mesh, texture,
// material, light and skybox of the model looks as it does in MuJoCo. It draws from its own copy
// of the robot's model (the shared one stays read-only) with the offscreen buffer sized to the
// picture. Needs an OffscreenContext current on the calling thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "sigel/render/camera_path.h"
#include "sigel/sim/robot.h"

namespace sigel::render {

// largest picture side, pixels (llvmpipe and MuJoCo's buffers handle it; video players do too)
inline constexpr int kMaxPictureSide = 4096;
inline constexpr int kMinPictureSide = 16;

class FrameRenderer {
 public:
  // throws InputError for a size outside [kMinPictureSide, kMaxPictureSide], RenderError when
  // MuJoCo cannot set up its OpenGL resources
  FrameRenderer(const sim::Robot& robot, int width, int height);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // --- the pose ----------------------------------------------------------------
  // one recorded frame (sim::Trajectory): nq joint positions and, for mocap bodies, 7 numbers
  // each (may be empty); rebuilds every body, geom, camera and light pose from them
  void SetPose(std::span<const double> qpos, std::span<const double> mocap);
  // the torso's position in the current pose, m
  void TorsoPosition(double out[3]) const;
  // radius of a sphere around the torso that holds every geom of the robot's own bodies in the
  // current pose (the floor and other world geoms excluded), m
  double RobotRadius() const;
  // height of the lowest point of those geoms' bounding spheres in the current pose, m
  double RobotBottom() const;
  // the model's field of view for free cameras, degrees
  double fovy() const;

  // --- drawing -------------------------------------------------------------------
  // the current pose seen from `camera`, with a two-column overlay in the top left corner
  // (newline-separated labels and values; empty: none); then pixels() holds the picture
  void Draw(const CameraPose& camera, const std::string& labels, const std::string& values);
  // RGB, 3 bytes per pixel, rows from the top of the picture down
  std::span<const std::uint8_t> pixels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_;
  int height_;
};

}  // namespace sigel::render
