// One evaluator shared by several clients: each client sees its own ids, gets only its own
// results, and a client that waits keeps for the others what arrives for them meanwhile.
#include "sigel/eval/shared_evaluator.h"

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/vm/program_text.h"

namespace sigel::eval {
namespace {

// answers in submission order with fitness = number of lines, recording the ids it was given
class FifoEvaluator final : public Evaluator {
 public:
  void Submit(std::uint64_t id, const vm::Program& program) override {
    ids.push_back(id);
    queue.emplace_back(id, static_cast<double>(program.size()));
  }
  EvalOutcome Receive() override {
    EvalOutcome out;
    out.id = queue.front().first;
    out.result.fitness = queue.front().second;
    queue.pop_front();
    return out;
  }
  int workers() const override { return 5; }

  std::deque<std::pair<std::uint64_t, double>> queue;
  std::vector<std::uint64_t> ids;
};

const vm::Program kOne = vm::ParseProgram("MOVE 1\n");
const vm::Program kTwo = vm::ParseProgram("LOAD 0,9\nMOVE 1\n");
const vm::Program kThree = vm::ParseProgram("LOAD 0,9\nMOVE 1\nMOVE 2\n");

TEST(SharedEvaluator, EachClientGetsItsOwnResultsUnderItsOwnIds) {
  FifoEvaluator inner;
  SharedEvaluator share(inner);
  Evaluator& a = share.AddClient();
  Evaluator& b = share.AddClient();
  EXPECT_EQ(share.clients(), 2u);
  EXPECT_EQ(a.workers(), 5);
  // both clients use id 1: the shared evaluator sees ids unique across them
  a.Submit(1, kOne);
  b.Submit(1, kTwo);
  a.Submit(2, kThree);
  EXPECT_EQ(inner.ids, (std::vector<std::uint64_t>{1, 2, 3}));
  // nothing taken yet: nothing at hand
  EXPECT_FALSE(a.TryReceive().has_value());
  EXPECT_EQ(share.ReceiveAny(), 0u);  // a's job 1
  EXPECT_FALSE(b.TryReceive().has_value());
  const std::optional<EvalOutcome> first = a.TryReceive();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->id, 1u);
  EXPECT_EQ(first->result.fitness, 1.0);
  // a waits for its job 2; b's result, which comes first, is kept for b
  const EvalOutcome second = a.Receive();
  EXPECT_EQ(second.id, 2u);
  EXPECT_EQ(second.result.fitness, 3.0);
  const std::optional<EvalOutcome> kept = b.TryReceive();
  ASSERT_TRUE(kept.has_value());
  EXPECT_EQ(kept->id, 1u);
  EXPECT_EQ(kept->result.fitness, 2.0);
  EXPECT_FALSE(b.TryReceive().has_value());
}

}  // namespace
}  // namespace sigel::eval
