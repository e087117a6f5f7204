// The subcommands of the sigel command line; each Add* registers its own options and callback.
#pragma once

#include <CLI/CLI.hpp>

namespace sigel::eval {
class MpiSession;
}  // namespace sigel::eval
namespace sigel::experiment {
struct RobotCheck;
}  // namespace sigel::experiment

namespace sigel::app {

// sigel vm run | analyse | generate
void AddVmCommands(CLI::App& app);

// sigel robots, check, eval
void AddSimCommands(CLI::App& app);

// "  start: ..." (how the robot came to rest, sim::DescribeSettle); a robot that did not come to
// rest is also a warning on stderr
void PrintStart(const experiment::RobotCheck& robot);

// sigel run, resume, status, export; under mpirun, `mpi`'s workers evaluate for rank 0
void AddRunCommands(CLI::App& app, const eval::MpiSession& mpi);

// sigel report
void AddReportCommand(CLI::App& app);

// sigel render
void AddRenderCommand(CLI::App& app);

// sigel bench vm | eval | evolve | schedule
void AddBenchCommands(CLI::App& app);

// sigel serve (the dashboard), and sigel bench serve (its cost to a run); after AddBenchCommands
void AddServeCommands(CLI::App& app);

}  // namespace sigel::app
