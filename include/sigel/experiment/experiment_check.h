// What `sigel check` and the dashboard's /api/check establish about an experiment before it
// runs: its robot loads and settles, and the programs it imports read and decode. One check, two
// ways of saying it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sigel/config/experiment.h"

namespace sigel::sim {
class Robot;
}

namespace sigel::experiment {

// the robot as a run would load it
struct RobotCheck {
  std::string name;
  std::size_t actuators = 0;
  std::size_t channels = 0;
  std::string start;  // how it came to rest (sim::DescribeSettle)
  bool settle_warning = false;
  std::vector<std::string> not_reproduced;  // parts of a SIGEL 1.3 robot MuJoCo cannot model

  static RobotCheck Of(const sim::Robot& robot);

  // "NAME (A actuators, C sensor channels)"
  std::string Summary() const;
};

struct ExperimentCheck {
  std::string name;
  int runs = 0;
  std::string fitness;
  RobotCheck robot;
  std::string import_from;      // init.import
  std::size_t imports = 0;      // programs read from it
  int imported_population = 0;  // how many of the first population they seed

  // "experiment "NAME", N run(s), robot ROBOT, fitness F" (ROBOT: RobotCheck::Summary)
  std::string Summary() const;
};

// loads the robot; InputError as Robot::Load throws it
RobotCheck CheckRobot(const config::Experiment& e);

// the robot, then the imports (CheckedImports); InputError naming the key, file and line
ExperimentCheck Check(const config::Experiment& e);

// the summary line with a robot checked elsewhere (the dashboard keeps robot checks)
ExperimentCheck Check(const config::Experiment& e, RobotCheck robot);

}  // namespace sigel::experiment
