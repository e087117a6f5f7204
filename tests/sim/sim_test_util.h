// Helpers for the sim tests: inline models, scripted programs, and a fixture that fails a test
// on any MuJoCo warning.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/sim/mujoco_errors.h"
#include "sigel/sim/mujoco_ptr.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/program_text.h"

namespace sigel::sim::testing {

class SimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    InstallMujocoHandlers();
    TakeMujocoWarning();
  }
  void TearDown() override { EXPECT_EQ(TakeMujocoWarning(), "") << "MuJoCo warned"; }
};

inline std::string DataPath(const std::string& name) { return std::string(SIGEL_TEST_DATA_DIR) + "/" + name; }

inline Robot LoadBuiltin(const std::string& name, double timestep = kDefaultTimestep) {
  RobotDef def;
  def.model = name;
  def.timestep = timestep;
  return Robot::Load(def);
}

inline vm::DecodedProgram DecodeText(const std::string& text, const vm::ControllerDef& def = {}) {
  return vm::Decode(vm::ParseProgram(text), def);
}

// drives every actuator in turn, alternating full forward and full backward commands
inline const char* kCycleActuators =
    "LOAD 2,1\n"
    "LOAD 0,127\n"
    "MOVE 1\n"
    "ADD 1,2\n"
    "LOAD 0,-127\n"
    "MOVE 1\n"
    "ADD 1,2\n";

// a model from an MJCF string (MuJoCo test style)
inline ModelPtr LoadInline(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "inline.xml", static_cast<int>(xml.size()));
  const int f = mj_findFileVFS(vfs.get(), "inline.xml");
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[f]));
  char error[1000] = "";
  ModelPtr m(mj_loadXML("inline.xml", vfs.get(), error, sizeof error));
  mj_deleteVFS(vfs.get());
  EXPECT_TRUE(m) << error;
  return m;
}

}  // namespace sigel::sim::testing
