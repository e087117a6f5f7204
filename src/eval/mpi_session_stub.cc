// The session where sigel is built without MPI: always one process alone.
#include <cstdlib>
#include <memory>
#include <string>

#include "sigel/eval/mpi_session.h"

namespace sigel::eval {

MpiSession::MpiSession(int& /*argc*/, char**& /*argv*/) {}

MpiSession::~MpiSession() = default;

void MpiSession::Abort(int code) { std::exit(code); }

std::unique_ptr<Evaluator> MpiSession::Distribute(const std::string& /*resolved_experiment*/,
                                                  const sim::RobotDef& /*robot*/, EvalSetup /*setup*/,
                                                  int /*threads*/) const {
  return nullptr;
}

}  // namespace sigel::eval
