// The scheduler simulator checked against a real run (`sigel bench schedule --check`): the
// experiment runs for real on local threads that record each program's result and wall time,
// and the same evolution replays on the virtual clock with those times, so that the replay's
// makespan tests the clock's model of the scheduler itself.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>

#include "bench/virtual_clock.h"
#include "sigel/common/hash.h"
#include "sigel/config/experiment.h"
#include "sigel/eval/evaluator.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/robot.h"

namespace sigel::bench {

// --- the recording backend ---------------------------------------------------------

// the local threads backend, keeping every evaluation's result and wall time by program
class RecordingEvaluator final : public eval::Evaluator {
 public:
  struct Seen {
    sim::EpisodeResult result;
    double seconds = 0.0;  // summed over its evaluations
    int count = 0;
  };
  RecordingEvaluator(const eval::EvalSetup& setup, int threads);
  void Submit(std::uint64_t id, const vm::Program& program) override;
  eval::EvalOutcome Receive() override;
  int workers() const override { return inner_.workers(); }
  const std::unordered_map<Hash128, Seen, Hash128Hasher>& seen() const { return seen_; }

  // a job model giving each program its recorded result and mean wall time; a program never
  // seen counts in `unknown` and takes no time (the model refers to both)
  JobModel Replay(int& unknown) const;

 private:
  eval::ThreadEvaluator inner_;
  std::unordered_map<std::uint64_t, Hash128> programs_;
  std::unordered_map<Hash128, Seen, Hash128Hasher> seen_;
};

// --- the check ---------------------------------------------------------------------------

struct ScheduleCheck {
  double measured_seconds = 0.0;  // the real run's wall time
  std::size_t programs = 0;       // distinct programs evaluated for real
  double work_seconds = 0.0;      // their wall times, summed
  int unknown = 0;                // replayed jobs whose program the real run never evaluated
  double replay_seconds = 0.0;    // the replay's makespan on the virtual clock
};

// runs `e` (random starts only: InputError if it imports programs) side by side on `workers`
// threads into a scratch folder that is removed afterwards, and replays it on the clock;
// `source` is the experiment's file, as the folder records it
ScheduleCheck CheckSchedule(const config::Experiment& e, const std::string& source, const sim::Robot& robot,
                            int workers);

}  // namespace sigel::bench
