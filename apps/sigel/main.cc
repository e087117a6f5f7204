// sigel: evolves control programs for walking robots by linear genetic programming.
// Exit codes: 0 success, 1 failure (bad input, failed run), 2 usage error.
#include <cstdio>
#include <exception>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "sigel/common/error.h"
#include "sigel/common/version.h"
#include "sigel/eval/mpi_session.h"

namespace {

int Main(int argc, char** argv, const sigel::eval::MpiSession& mpi) {
  CLI::App app{"sigel: evolves walking-robot controllers by linear genetic programming", "sigel"};
  app.set_version_flag("--version", sigel::VersionLine());
  app.require_subcommand(1);
  sigel::app::AddVmCommands(app);
  sigel::app::AddSimCommands(app);
  sigel::app::AddRunCommands(app, mpi);
  sigel::app::AddReportCommand(app);
  sigel::app::AddBenchCommands(app);
  sigel::app::AddRenderCommand(app);
  sigel::app::AddServeCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return 0;
}

// under mpirun a failing rank ends the whole job, after saying why
int Fail(const sigel::eval::MpiSession& mpi) {
  if (mpi.distributed()) {
    std::fflush(stderr);
    sigel::eval::MpiSession::Abort(1);
  }
  return 1;
}

std::string RankPrefix(const sigel::eval::MpiSession& mpi) {
  return mpi.distributed() ? fmt::format("rank {}: ", mpi.rank()) : "";
}

}  // namespace

int main(int argc, char** argv) {
  const sigel::eval::MpiSession mpi(argc, argv);
  try {
    return Main(argc, argv, mpi);
  } catch (const sigel::InputError& e) {
    fmt::print(stderr, "sigel: {}error: {}\n", RankPrefix(mpi), e.what());
    return Fail(mpi);
  } catch (const std::exception& e) {
    fmt::print(stderr, "sigel: {}failed: {}\n", RankPrefix(mpi), e.what());
    return Fail(mpi);
  } catch (...) {
    std::fputs("sigel: failed: unknown error\n", stderr);
    return Fail(mpi);
  }
}
