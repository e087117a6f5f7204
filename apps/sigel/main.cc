// sigel: evolves control programs for walking robots by linear genetic programming.
// Exit codes: 0 success, 1 failure (bad input, failed run), 2 usage error.
#include <cstdio>
#include <exception>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "sigel/common/error.h"

namespace {

int Main(int argc, char** argv) {
  CLI::App app{"sigel: evolves walking-robot controllers by linear genetic programming", "sigel"};
  app.set_version_flag("--version", "sigel 0.1.0");
  app.require_subcommand(1);
  sigel::app::AddVmCommands(app);
  sigel::app::AddSimCommands(app);
  sigel::app::AddRunCommands(app);
  sigel::app::AddReportCommand(app);
  sigel::app::AddBenchCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const sigel::InputError& e) {
    fmt::print(stderr, "sigel: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sigel: failed: {}\n", e.what());
    return 1;
  } catch (...) {
    std::fputs("sigel: failed: unknown error\n", stderr);
    return 1;
  }
}
