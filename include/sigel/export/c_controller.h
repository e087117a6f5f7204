// An evolved program as a standalone C99 controller for a real robot: a header and a source
// file with only <stdint.h>, no heap and no floating point in the step function, which issue
// exactly the MOVE commands (values and times) that the virtual machine issues on the same
// sensor readings. The code is generated from the opcode table (vm/opcode.h, its `c` column) and
// from the program's effective code (introns stripped, their time folded in). Format: docs/export.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sigel/vm/controller_def.h"
#include "sigel/vm/program.h"

namespace sigel::sim {
class Robot;
}

namespace sigel::exporter {

// --- what the exported file needs to know -------------------------------------------------

struct CSensor {
  std::string name;
  std::string reading;  // how the caller computes it, e.g. "joint angle over [-0.5, 0.5] rad"
};

struct CActuator {
  std::string name;
  bool force = true;  // a force command lasts move_time; a position target holds
  double lo = -1.0;   // control range that the command's [-1, 1] maps onto
  double hi = 1.0;
  double rest = 0.0;  // control when idle
};

struct CExportDef {
  std::string name = "sigel_controller";  // C identifier prefix and file stem
  vm::ControllerDef controller;
  double timestep = 0.0;  // s: the control period, one call of NAME_step (DescribeRobot: the robot's step)
  std::vector<CSensor> sensors;
  std::vector<CActuator> actuators;
  std::vector<std::string> provenance;  // lines for the header comment (experiment, run, fitness, ...)
};

// the sensors and actuators of `robot`, as its Robot::ReadSensors and Robot::Control see them,
// called once per step of its model
CExportDef DescribeRobot(const sim::Robot& robot, const vm::ControllerDef& controller);

// --- the export -------------------------------------------------------------------------------

struct CController {
  std::string header_name;  // NAME.h
  std::string header;
  std::string source;  // includes NAME.h
};

// a C identifier (letters, digits, '_', not starting with a digit) whose header NAME.h shadows
// no standard C header (stdint.h, math.h, ...; any case), else InputError
void CheckCName(const std::string& name);

// Throws InputError for a program the controller's language rejects (as Decode does) and for
// a bad name. `def.controller` must be valid.
CController ExportC(const vm::Program& program, const CExportDef& def);

}  // namespace sigel::exporter
