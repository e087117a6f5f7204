// A process's place in an MPI job (mpirun/srun). Rank 0 runs the experiment and hands its
// evaluations out (mpi_evaluator.h); every other rank is a worker that only evaluates and writes
// nothing. Without mpirun, or where sigel is built without MPI (SIGEL_WITH_MPI off), a session
// is one process alone: rank 0 of 1, nothing distributed, and no #ifdef for its callers.
#pragma once

#include <memory>
#include <string>

#include "sigel/eval/episode_evaluation.h"
#include "sigel/eval/evaluator.h"
#include "sigel/sim/robot.h"

namespace sigel::eval {

class MpiSession {
 public:
  // --- the job -----------------------------------------------------------------------

  // initialises MPI only when the process was started by mpirun/srun (a plain start needs no
  // MPI); at most one session per process, for its whole life (MPI cannot start twice)
  MpiSession(int& argc, char**& argv);
  ~MpiSession();  // finalises MPI
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }  // MPI is initialised
  int rank() const { return rank_; }
  int size() const { return size_; }
  // two or more ranks: rank 0 runs, the others evaluate for it
  bool distributed() const { return active_ && size_ > 1; }
  // a rank other than 0 of a distributed job: serves evaluations (Distribute), then exits
  bool worker() const { return distributed() && rank_ > 0; }

  // ends every rank of the job (after this rank has printed why)
  [[noreturn]] static void Abort(int code);

  // --- one experiment over the ranks -----------------------------------------------------

  // Every rank of a distributed job first checks that it loaded rank 0's experiment (its
  // resolved text; InputError on every rank if any differs). A worker then loads `robot` into
  // `setup` and evaluates what rank 0 sends, on `threads` threads, until rank 0 says stop, and
  // gets null; rank 0 gets the evaluator that hands the evaluations out. Not distributed: null.
  std::unique_ptr<Evaluator> Distribute(const std::string& resolved_experiment, const sim::RobotDef& robot,
                                        EvalSetup setup, int threads) const;

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace sigel::eval
