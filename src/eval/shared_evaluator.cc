#include "sigel/eval/shared_evaluator.h"

#include <cassert>
#include <deque>

namespace sigel::eval {

class SharedEvaluator::Client final : public Evaluator {
 public:
  Client(SharedEvaluator& share, std::size_t number) : share_(share), number_(number) {}

  void Submit(std::uint64_t id, const vm::Program& program) override { share_.Submit(number_, id, program); }
  EvalOutcome Receive() override {
    while (kept_.empty()) share_.ReceiveAny();
    return Pop();
  }
  // only what the share has taken already: polling the shared evaluator here would take results
  // of other clients that nobody hands them until the next ReceiveAny
  std::optional<EvalOutcome> TryReceive() override {
    if (kept_.empty()) return std::nullopt;
    return Pop();
  }
  int workers() const override { return share_.inner_.workers(); }

  void Keep(const EvalOutcome& outcome) { kept_.push_back(outcome); }

 private:
  EvalOutcome Pop() {
    EvalOutcome out = kept_.front();
    kept_.pop_front();
    return out;
  }

  SharedEvaluator& share_;
  std::size_t number_;
  std::deque<EvalOutcome> kept_;
};

SharedEvaluator::SharedEvaluator(Evaluator& inner) : inner_(inner) {}
SharedEvaluator::~SharedEvaluator() = default;

Evaluator& SharedEvaluator::AddClient() {
  clients_.push_back(std::make_unique<Client>(*this, clients_.size()));
  return *clients_.back();
}

void SharedEvaluator::Submit(std::size_t client, std::uint64_t id, const vm::Program& program) {
  const std::uint64_t job = next_job_++;
  jobs_[job] = {client, id};
  inner_.Submit(job, program);
}

std::size_t SharedEvaluator::ReceiveAny() {
  EvalOutcome outcome = inner_.Receive();
  const auto it = jobs_.find(outcome.id);
  assert(it != jobs_.end() && "a result of a job no client submitted");
  const auto [client, id] = it->second;
  jobs_.erase(it);
  outcome.id = id;
  clients_[client]->Keep(outcome);
  return client;
}

}  // namespace sigel::eval
