#include "sigel/experiment/experiment_check.h"

#include <utility>

#include <fmt/format.h>

#include "sigel/experiment/output_folder.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/robot.h"

namespace sigel::experiment {

std::string RobotCheck::Summary() const {
  return fmt::format("{} ({} actuators, {} sensor channels)", name, actuators, channels);
}

std::string ExperimentCheck::Summary() const {
  return fmt::format("experiment \"{}\", {} run(s), robot {}, fitness {}", name, runs, robot.Summary(), fitness);
}

RobotCheck CheckRobot(const config::Experiment& e) {
  return RobotCheck::Of(sim::Robot::Load(e.robot));
}

RobotCheck RobotCheck::Of(const sim::Robot& robot) {
  return {robot.name(),
          robot.actuators().size(),
          robot.channels().size(),
          sim::DescribeSettle(robot.settle()),
          robot.settle().warning(),
          robot.not_reproduced()};
}

ExperimentCheck Check(const config::Experiment& e, RobotCheck robot) {
  ExperimentCheck c;
  c.name = e.name;
  c.runs = e.runs;
  c.fitness = std::string(sim::FitnessName(e.fitness.function));
  c.robot = std::move(robot);
  c.import_from = e.init.import;
  c.imports = CheckedImports(e).size();
  if (c.imports > 0) c.imported_population = config::ImportCount(e);
  return c;
}

ExperimentCheck Check(const config::Experiment& e) { return Check(e, CheckRobot(e)); }

}  // namespace sigel::experiment
