// Helpers for the render tests: picture statistics, and a fixture that fails a test on any
// MuJoCo warning (as the sim tests do).
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include "sigel/sim/mujoco_errors.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_text.h"

namespace sigel::render::testing {

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::InstallMujocoHandlers();
    sim::TakeMujocoWarning();
  }
  void TearDown() override { EXPECT_EQ(sim::TakeMujocoWarning(), "") << "MuJoCo warned"; }
};

inline sim::Robot LoadBuiltin(const std::string& name) {
  sim::RobotDef def;
  def.model = name;
  return sim::Robot::Load(def);
}

inline vm::DecodedProgram Oscillator() {
  return vm::Decode(vm::LoadProgramFile(std::string(SIGEL_SOURCE_DIR) + "/experiments/programs/oscillator.txt"), {});
}

// variance of the grey level (0..255) over every pixel of an RGB picture: 0 for a blank one
inline double GreyVariance(std::span<const std::uint8_t> rgb) {
  double sum = 0.0;
  double square = 0.0;
  const std::size_t n = rgb.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    const double y = (rgb[3 * i] + rgb[3 * i + 1] + rgb[3 * i + 2]) / 3.0;
    sum += y;
    square += y * y;
  }
  const double mean = sum / static_cast<double>(n);
  return square / static_cast<double>(n) - mean * mean;
}

// mean absolute difference per byte of two pictures of the same size
inline double MeanDifference(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d += std::abs(static_cast<int>(a[i]) - static_cast<int>(b[i]));
  return d / static_cast<double>(a.size());
}

// pixels of the built-in robots' blue torso (rgba 0.3 0.4 0.7, lit) in the middle third of the
// picture, where the grey floor is and the sky is not
inline int TorsoBluePixels(std::span<const std::uint8_t> rgb, int width, int height) {
  int count = 0;
  for (int y = height / 3; y < 2 * height / 3; ++y) {
    for (int x = width / 3; x < 2 * width / 3; ++x) {
      const std::uint8_t* p = rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                                static_cast<std::size_t>(x));
      if (p[2] > p[0] + 50 && p[2] > p[1] + 30) ++count;
    }
  }
  return count;
}

}  // namespace sigel::render::testing
