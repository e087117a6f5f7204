// One evaluator shared by several clients, each an Evaluator of its own: the runs a RunSet plays
// side by side, each through its own cache. A client's jobs reach the shared evaluator under ids
// unique across the clients, and its results come back to it alone, under its own ids.
//
// Results are taken from the shared evaluator one at a time, by ReceiveAny or by a client's
// Receive, and kept for their client until it asks. The share lives in one thread, the caller's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "sigel/eval/evaluator.h"

namespace sigel::eval {

class SharedEvaluator {
 public:
  explicit SharedEvaluator(Evaluator& inner);
  ~SharedEvaluator();
  SharedEvaluator(const SharedEvaluator&) = delete;
  SharedEvaluator& operator=(const SharedEvaluator&) = delete;

  // a new client, numbered 0, 1, ... in the order they are added; it lives as long as the share.
  // Its Receive waits for its own next result; its TryReceive gives one already kept for it.
  Evaluator& AddClient();
  std::size_t clients() const { return clients_.size(); }

  // waits for the shared evaluator's next result, keeps it for its client and returns the
  // client's number; some client must have a job outstanding
  std::size_t ReceiveAny();

 private:
  class Client;

  void Submit(std::size_t client, std::uint64_t id, const vm::Program& program);

  Evaluator& inner_;
  std::vector<std::unique_ptr<Client>> clients_;
  std::uint64_t next_job_ = 1;
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::uint64_t>> jobs_;  // shared id -> client, its id
};

}  // namespace sigel::eval
