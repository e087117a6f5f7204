#include "bench/recording_evaluator.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/experiment/observer.h"
#include "sigel/experiment/output_folder.h"

namespace sigel::bench {

RecordingEvaluator::RecordingEvaluator(const eval::EvalSetup& setup, int threads) : inner_(setup, threads) {}

void RecordingEvaluator::Submit(std::uint64_t id, const vm::Program& program) {
  programs_[id] = ProgramHash(program);
  inner_.Submit(id, program);
}

eval::EvalOutcome RecordingEvaluator::Receive() {
  eval::EvalOutcome out = inner_.Receive();
  const auto it = programs_.find(out.id);
  Seen& seen = seen_[it->second];
  seen.result = out.result;
  seen.seconds += out.seconds;
  ++seen.count;
  programs_.erase(it);
  return out;
}

JobModel RecordingEvaluator::Replay(int& unknown) const {
  return [this, &unknown](std::uint64_t id, const Hash128& program) {
    eval::EvalOutcome out;
    const auto it = seen_.find(program);
    if (it == seen_.end()) {
      ++unknown;  // cannot happen while the replay is the same evolution
      return SyntheticJob(id, {0.0});
    }
    out.result = it->second.result;
    out.seconds = it->second.seconds / it->second.count;
    return out;
  };
}

ScheduleCheck CheckSchedule(const config::Experiment& e, const std::string& source, const sim::Robot& robot,
                            int workers) {
  if (e.init.import_fraction > 0.0) {
    throw InputError("bench schedule --check: the experiment imports programs; the check plays random starts only");
  }
  const std::string dir = (std::filesystem::temp_directory_path() / fmt::format("sigel-bench-{}", ::getpid())).string();
  std::filesystem::remove_all(dir);
  RecordingEvaluator recording(
      eval::EvalSetup{.robot = &robot, .controller = e.controller, .simulation = e.simulation, .fitness = e.fitness},
      workers);
  experiment::Observer silent;
  ScheduleCheck check;
  {
    experiment::OutputFolder folder = experiment::OutputFolder::Create(dir, e, source, true);
    check.measured_seconds = folder.Run(recording, silent).wall_seconds;
  }
  std::filesystem::remove_all(dir);
  check.programs = recording.seen().size();
  for (const auto& [hash, seen] : recording.seen()) check.work_seconds += seen.seconds;
  const auto cache_entries = static_cast<std::size_t>(e.cache_entries);
  const JobModel replayed = recording.Replay(check.unknown);
  const VirtualPlay replay =
      PlayVirtual(e.evolution, e.controller, e.seed, e.runs, workers, cache_entries, true, replayed);
  check.replay_seconds = replay.makespan;
  return check;
}

}  // namespace sigel::bench
