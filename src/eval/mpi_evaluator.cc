#include "sigel/eval/mpi_evaluator.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include "sigel/common/error.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/vm/program_binary.h"

namespace sigel::eval {

namespace {

enum Tag : int { kHello = 1, kJob = 2, kResult = 3, kStop = 4 };

// a result as it travels: plain data, read back on an alike rank
struct WireResult {
  std::uint64_t id;
  double fitness;
  double distance;
  std::int64_t steps;
  double simulated_seconds;
  std::int32_t end_reason;
};

// idle ranks poll instead of spinning inside MPI, so that they leave the cores to the
// evaluations: the pause doubles from 20 µs to 1 ms while nothing happens
class Backoff {
 public:
  void Reset() { pause_ = kMin; }
  void Wait() {
    std::this_thread::sleep_for(pause_);
    pause_ = std::min(pause_ * 2, kMax);
  }

 private:
  static constexpr std::chrono::microseconds kMin{20};
  static constexpr std::chrono::microseconds kMax{1000};
  std::chrono::microseconds pause_ = kMin;
};

}  // namespace

MpiEvaluator::MpiEvaluator(const MpiSession& session)
    : session_(session),
      capacity_(static_cast<std::size_t>(session.size()), 0),
      busy_(static_cast<std::size_t>(session.size()), 0) {
  for (int r = 1; r < session.size(); ++r) {
    int threads = 0;
    MPI_Recv(&threads, 1, MPI_INT, r, kHello, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    // one job more than threads: the next evaluation is already there when a thread finishes,
    // so no thread waits for the round trip to rank 0
    capacity_[static_cast<std::size_t>(r)] = threads + 1;
    total_capacity_ += threads;
  }
}

MpiEvaluator::~MpiEvaluator() {
  for (int r = 1; r < session_.size(); ++r) MPI_Send(nullptr, 0, MPI_BYTE, r, kStop, MPI_COMM_WORLD);
}

void MpiEvaluator::Submit(std::uint64_t id, const vm::Program& program) {
  std::vector<std::uint8_t> message(8);
  std::memcpy(message.data(), &id, 8);
  const std::vector<std::uint8_t> bytes = vm::EncodeProgram(program);
  message.insert(message.end(), bytes.begin(), bytes.end());
  waiting_.emplace_back(id, std::move(message));
  Dispatch();
}

// hands waiting jobs to the ranks with free threads, the least loaded first
void MpiEvaluator::Dispatch() {
  while (!waiting_.empty()) {
    int best = -1;
    for (int r = 1; r < session_.size(); ++r) {
      const auto u = static_cast<std::size_t>(r);
      if (busy_[u] < capacity_[u] && (best < 0 || busy_[u] * capacity_[static_cast<std::size_t>(best)] <
                                                      busy_[static_cast<std::size_t>(best)] * capacity_[u])) {
        best = r;
      }
    }
    if (best < 0) return;
    const std::vector<std::uint8_t>& message = waiting_.front().second;
    MPI_Send(message.data(), static_cast<int>(message.size()), MPI_BYTE, best, kJob, MPI_COMM_WORLD);
    ++busy_[static_cast<std::size_t>(best)];
    waiting_.pop_front();
  }
}

EvalOutcome MpiEvaluator::Receive() {
  Dispatch();
  WireResult wire{};
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Irecv(&wire, sizeof wire, MPI_BYTE, MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &request);
  MPI_Status status;
  int done = 0;
  Backoff backoff;
  while (true) {
    MPI_Test(&request, &done, &status);
    if (done != 0) break;
    backoff.Wait();
  }
  --busy_[static_cast<std::size_t>(status.MPI_SOURCE)];
  Dispatch();
  EvalOutcome out;
  out.id = wire.id;
  out.result.fitness = wire.fitness;
  out.result.distance = wire.distance;
  out.result.steps = wire.steps;
  out.result.simulated_seconds = wire.simulated_seconds;
  out.result.end_reason = static_cast<sim::EndReason>(wire.end_reason);
  return out;
}

void ServeEvaluations(const MpiSession& session, const EvalSetup& setup, int threads) {
  (void)session;
  ThreadEvaluator local(setup, threads);
  int capacity = local.workers();
  MPI_Send(&capacity, 1, MPI_INT, 0, kHello, MPI_COMM_WORLD);
  std::vector<std::uint8_t> buffer;
  Backoff backoff;
  while (true) {
    bool worked = false;
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag != 0) {
      int count = 0;
      MPI_Get_count(&status, MPI_BYTE, &count);
      buffer.resize(static_cast<std::size_t>(count));
      MPI_Recv(buffer.data(), count, MPI_BYTE, 0, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (status.MPI_TAG == kStop) return;
      if (count < 8) throw InputError("MPI: a malformed job arrived from rank 0");
      std::uint64_t id = 0;
      std::memcpy(&id, buffer.data(), 8);
      local.Submit(id, vm::DecodeProgramBytes(std::span<const std::uint8_t>(buffer).subspan(8), "MPI job"));
      worked = true;
    }
    while (std::optional<EvalOutcome> r = local.TryReceive()) {
      const WireResult wire{
          r->id,           r->result.fitness,           r->result.distance,
          r->result.steps, r->result.simulated_seconds, static_cast<std::int32_t>(r->result.end_reason)};
      MPI_Send(&wire, sizeof wire, MPI_BYTE, 0, kResult, MPI_COMM_WORLD);
      worked = true;
    }
    if (worked) {
      backoff.Reset();
    } else {
      backoff.Wait();
    }
  }
}

}  // namespace sigel::eval
