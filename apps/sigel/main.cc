// sigel: evolves control programs for walking robots by linear genetic programming.
// Exit codes: 0 success, 1 failure (bad input, failed run), 2 usage error.
#include <cstdio>
#include <exception>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "sigel/common/error.h"
#include "sigel/common/version.h"
#ifdef SIGEL_HAVE_MPI
#include "sigel/eval/mpi_evaluator.h"
#endif

namespace {

int Main(int argc, char** argv) {
  CLI::App app{"sigel: evolves walking-robot controllers by linear genetic programming", "sigel"};
  app.set_version_flag("--version", sigel::VersionLine());
  app.require_subcommand(1);
  sigel::app::AddVmCommands(app);
  sigel::app::AddSimCommands(app);
  sigel::app::AddRunCommands(app);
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

}  // namespace

// under mpirun a failing rank ends the whole job, after saying why
int Fail() {
#ifdef SIGEL_HAVE_MPI
  const sigel::eval::MpiSession* mpi = sigel::eval::MpiSession::current();
  if (mpi != nullptr && mpi->active() && mpi->size() > 1) {
    std::fflush(stderr);
    sigel::eval::MpiSession::Abort(1);
  }
#endif
  return 1;
}

std::string RankPrefix() {
#ifdef SIGEL_HAVE_MPI
  const sigel::eval::MpiSession* mpi = sigel::eval::MpiSession::current();
  if (mpi != nullptr && mpi->active() && mpi->size() > 1) return fmt::format("rank {}: ", mpi->rank());
#endif
  return "";
}

int main(int argc, char** argv) {
#ifdef SIGEL_HAVE_MPI
  const sigel::eval::MpiSession mpi(argc, argv);
#endif
  try {
    return Main(argc, argv);
  } catch (const sigel::InputError& e) {
    fmt::print(stderr, "sigel: {}error: {}\n", RankPrefix(), e.what());
    return Fail();
  } catch (const std::exception& e) {
    fmt::print(stderr, "sigel: {}failed: {}\n", RankPrefix(), e.what());
    return Fail();
  } catch (...) {
    std::fputs("sigel: failed: unknown error\n", stderr);
    return Fail();
  }
}
