#include "sigel/eval/mpi_session.h"

#include <mpi.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/hash.h"
#include "sigel/eval/mpi_evaluator.h"

namespace sigel::eval {

namespace {

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

// every rank passes the text of the experiment it loaded; throws InputError on every rank if
// any differs from rank 0's
void CheckSameExperiment(const MpiSession& session, const std::string& resolved_experiment) {
  const std::uint64_t mine = Fnv1a64(resolved_experiment);
  std::vector<std::uint64_t> all(static_cast<std::size_t>(session.size()));
  MPI_Allgather(&mine, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD);
  for (std::size_t r = 1; r < all.size(); ++r) {
    if (all[r] != all[0]) {
      throw InputError(
          fmt::format("rank {} loaded a different experiment than rank 0 (digest {:016x} vs {:016x}); "
                      "every rank must see the same files",
                      r, all[r], all[0]));
    }
  }
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!LaunchedByMpi()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

void MpiSession::Abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

std::unique_ptr<Evaluator> MpiSession::Distribute(const std::string& resolved_experiment, const sim::RobotDef& robot,
                                                  EvalSetup setup, int threads) const {
  if (!distributed()) return nullptr;
  CheckSameExperiment(*this, resolved_experiment);
  if (worker()) {
    const sim::Robot loaded = sim::Robot::Load(robot);
    setup.robot = &loaded;
    ServeEvaluations(*this, setup, threads);
    return nullptr;
  }
  return std::make_unique<MpiEvaluator>(*this);
}

}  // namespace sigel::eval
