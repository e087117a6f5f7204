// The scheduler simulator of `sigel bench schedule`: the real scheduler (evolution, dependency
// schedule, run set, cache) plays against W workers on a virtual clock, each job taking the wall
// time a job model gives it, so that a schedule's makespan is predicted without the machines.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <utility>
#include <vector>

#include "sigel/common/hash.h"
#include "sigel/config/experiment.h"
#include "sigel/eval/evaluator.h"
#include "sigel/evo/evolution_def.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/program.h"

namespace sigel::bench {

// --- job models: what a job takes and gives ----------------------------------------

// a job: (its id, its program's hash) -> its wall time and its result
using JobModel = std::function<eval::EvalOutcome(std::uint64_t id, const Hash128& program)>;

// the hash a job model is given: of the program's binary encoding
Hash128 ProgramHash(const vm::Program& program);

// the synthetic model: a fitness that is a fixed function of the job, and a wall time drawn
// from `samples` by the job
eval::EvalOutcome SyntheticJob(std::uint64_t id, const std::vector<double>& samples);

// wall seconds of `n` episodes of random programs of the experiment, measured one at a time
std::vector<double> MeasureEpisodes(const config::Experiment& e, const sim::Robot& robot, int n);

// --- the clock -----------------------------------------------------------------------

// W workers on a virtual clock: a job starts when a worker is free, takes the time the model
// gives its program, and results come back in the order they finish (the earliest end first,
// then the lowest id), so that the real scheduler plays as it would
class VirtualClock final : public eval::Evaluator {
 public:
  VirtualClock(int workers, JobModel model);
  void Submit(std::uint64_t id, const vm::Program& program) override;
  eval::EvalOutcome Receive() override;  // advances the clock to the job's end
  int workers() const override { return workers_; }
  double now() const { return now_; }
  double busy() const { return busy_; }  // worker seconds of the jobs started so far

 private:
  using Running = std::pair<double, eval::EvalOutcome>;  // (end, job)
  static bool Later(const Running& x, const Running& y);
  void Dispatch();

  int workers_;
  JobModel model_;
  std::deque<eval::EvalOutcome> waiting_;
  std::vector<Running> running_;  // a min-heap by end
  double now_ = 0.0;
  double busy_ = 0.0;
};

// --- evolutions played on the clock ---------------------------------------------------

struct VirtualPlay {
  double makespan = 0.0;
  double busy = 0.0;
  std::int64_t evaluations = 0;
  std::vector<double> generation_spans;  // of lane 0, generations 1..
};

// plays `runs` runs of `def` (seeds from `seed`) on `workers` virtual workers, side by side in
// one run set or one after another
VirtualPlay PlayVirtual(const evo::EvolutionDef& def, const vm::ControllerDef& controller, std::uint64_t seed, int runs,
                        int workers, std::size_t cache_entries, bool side_by_side, const JobModel& model);

// how far one generation's schedule can be spread over workers, in evaluation times
struct CriticalPath {
  double evaluations_per_generation = 0.0;  // the work, after generation 0
  double evaluations = 0.0;                 // the critical path, the mean over the generations
  double deepest = 0.0;                     // the longest critical path of a generation
};

// one run of `def` on unlimited workers with unit jobs; its programs have one line and there is
// no cache, so that the schedule depends on fitness only and every child counts on its path
CriticalPath PlayCriticalPath(evo::EvolutionDef def, const vm::ControllerDef& controller);

}  // namespace sigel::bench
