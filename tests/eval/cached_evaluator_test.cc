// The evaluation cache: keyed by behaviour (introns do not split keys, different behaviour never
// shares one), answers repeats without the inner evaluator, coalesces a repeat that arrives while
// its first is still running, and stays within its bound.
#include "sigel/eval/cached_evaluator.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/vm/effective_code.h"
#include "sigel/vm/program_text.h"

namespace sigel::eval {
namespace {

// counts what reaches it; answers with fitness = number of lines, on demand
class CountingEvaluator final : public Evaluator {
 public:
  void Submit(std::uint64_t id, const vm::Program& program) override {
    queue.push_back({id, static_cast<double>(program.size())});
    ++submitted;
  }
  EvalOutcome Receive() override {
    EvalOutcome out;
    out.id = queue.front().first;
    out.result.fitness = queue.front().second;
    out.result.steps = 500;
    queue.erase(queue.begin());
    return out;
  }
  int workers() const override { return 3; }

  std::vector<std::pair<std::uint64_t, double>> queue;
  int submitted = 0;
};

vm::ControllerDef Controller() {
  vm::ControllerDef def;
  def.language = vm::Language::AllInstructions();
  return def;
}

const vm::Program kWalk = vm::ParseProgram("LOAD 0,90\nMOVE 1\nLOAD 0,-90\nMOVE 1\n");
// kWalk with an intron: the same commands, each MOVE 1 ms later
const vm::Program kWalkLater = vm::ParseProgram("LOAD 0,90\nADD 5,6\nMOVE 1\nLOAD 0,-90\nMOVE 1\n");
const vm::Program kOther = vm::ParseProgram("LOAD 0,80\nMOVE 1\nLOAD 0,-90\nMOVE 1\n");

TEST(BehaviourKey, IntronsDoNotSplitKeysButBehaviourDoes) {
  const vm::ControllerDef def = Controller();
  EXPECT_FALSE(vm::BehaviourKey(kWalk, def) == vm::BehaviourKey(kOther, def));
  // an intron takes time: with it the MOVEs come 1 ms later, a different behaviour
  EXPECT_FALSE(vm::BehaviourKey(kWalk, def) == vm::BehaviourKey(kWalkLater, def));
  // but introns of the same duration are the same behaviour: their time is folded in
  const vm::Program a = vm::ParseProgram("LOAD 0,90\nADD 5,6\nMOVE 1\n");
  const vm::Program b = vm::ParseProgram("LOAD 0,90\nSUB 7,3\nMOVE 1\n");
  EXPECT_TRUE(vm::BehaviourKey(a, def) == vm::BehaviourKey(b, def));
  // immediates equal after wrapping to the register width, register designators equal mod 8
  EXPECT_TRUE(vm::BehaviourKey(vm::ParseProgram("LOAD 0,1\nMOVE 9\n"), def) ==
              vm::BehaviourKey(vm::ParseProgram("LOAD 0,257\nMOVE 1\n"), def));
  // which register a MOVE names, or which a register op writes, is behaviour
  EXPECT_FALSE(vm::BehaviourKey(vm::ParseProgram("LOAD 0,90\nMOVE 1\n"), def) ==
               vm::BehaviourKey(vm::ParseProgram("LOAD 0,90\nMOVE 2\n"), def));
  // R0 = sensor 5 - sensor 6, against sensor 6 - sensor 5: only the source registers differ
  const std::string head = "SENSE 5\nCOPY 3,0\nSENSE 6\nCOPY 4,0\nLOAD 0,0\n";
  EXPECT_FALSE(vm::BehaviourKey(vm::ParseProgram(head + "ADD 0,3\nSUB 0,4\nMOVE 1\n"), def) ==
               vm::BehaviourKey(vm::ParseProgram(head + "ADD 0,4\nSUB 0,3\nMOVE 1\n"), def));
  // the controller is part of the key
  vm::ControllerDef slow = def;
  slow.move_time = 0.2;
  EXPECT_FALSE(vm::BehaviourKey(kWalk, def) == vm::BehaviourKey(kWalk, slow));
}

TEST(CachedEvaluator, ARepeatIsAnsweredWithoutTheInnerEvaluator) {
  CountingEvaluator inner;
  CachedEvaluator cache(inner, Controller(), 100);
  EXPECT_EQ(cache.workers(), 3);
  const vm::Program a = vm::ParseProgram("LOAD 0,90\nADD 5,6\nMOVE 1\n");
  const vm::Program b = vm::ParseProgram("LOAD 0,90\nSUB 7,3\nMOVE 1\n");
  cache.Submit(1, a);
  const EvalOutcome first = cache.Receive();
  EXPECT_EQ(first.id, 1u);
  EXPECT_EQ(first.result.steps, 500);
  cache.Submit(2, b);
  const EvalOutcome second = cache.Receive();
  EXPECT_EQ(second.id, 2u);
  EXPECT_EQ(second.result.fitness, first.result.fitness);
  EXPECT_EQ(second.result.steps, 0);  // nothing simulated
  EXPECT_EQ(inner.submitted, 1);
  EXPECT_EQ(cache.hits(), 1);
}

TEST(CachedEvaluator, ARepeatOfARunningJobWaitsForIt) {
  CountingEvaluator inner;
  CachedEvaluator cache(inner, Controller(), 100);
  cache.Submit(1, kWalk);
  cache.Submit(2, kOther);
  cache.Submit(3, kWalk);  // while 1 is running
  EXPECT_EQ(inner.submitted, 2);
  std::map<std::uint64_t, double> got;
  for (int i = 0; i < 3; ++i) {
    const EvalOutcome o = cache.Receive();
    got[o.id] = o.result.fitness;
  }
  EXPECT_EQ(got.size(), 3u);
  EXPECT_EQ(got[3], got[1]);
  EXPECT_EQ(cache.hits(), 1);
}

TEST(CachedEvaluator, StaysWithinItsBoundDroppingTheLeastRecentlyUsed) {
  CountingEvaluator inner;
  CachedEvaluator cache(inner, Controller(), 2);
  std::vector<vm::Program> programs;
  for (int v = 1; v <= 3; ++v) programs.push_back(vm::ParseProgram("LOAD 0," + std::to_string(v) + "\nMOVE 1\n"));
  std::uint64_t id = 1;
  auto run = [&](const vm::Program& p) {
    cache.Submit(id++, p);
    cache.Receive();
  };
  run(programs[0]);
  run(programs[1]);
  run(programs[0]);  // a hit, and now the most recently used
  run(programs[2]);  // drops programs[1]
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(inner.submitted, 3);
  run(programs[0]);
  EXPECT_EQ(inner.submitted, 3);
  run(programs[1]);
  EXPECT_EQ(inner.submitted, 4);
  EXPECT_EQ(cache.hits(), 2);
}

TEST(CachedEvaluator, RememberedResultsAnswerLaterJobs) {
  CountingEvaluator inner;
  CachedEvaluator cache(inner, Controller(), 10);
  sim::EpisodeResult known;
  known.fitness = 0.25;
  cache.Remember(kWalk, known);
  cache.Submit(7, kWalk);
  EXPECT_EQ(cache.Receive().result.fitness, 0.25);
  EXPECT_EQ(inner.submitted, 0);
}

TEST(CachedEvaluator, CapacityZeroAndRejectedProgramsGoStraightThrough) {
  CountingEvaluator inner;
  CachedEvaluator off(inner, Controller(), 0);
  off.Submit(1, kWalk);
  off.Submit(2, kWalk);
  EXPECT_EQ(inner.submitted, 2);
  off.Receive();
  off.Receive();
  EXPECT_EQ(off.hits(), 0);
  vm::ControllerDef narrow = Controller();
  narrow.language = vm::Language::SigelWalking();  // no NOP
  CachedEvaluator cache(inner, narrow, 10);
  cache.Submit(3, vm::ParseProgram("NOP\n"));
  cache.Submit(4, vm::ParseProgram("NOP\n"));
  EXPECT_EQ(inner.submitted, 4);  // the evaluation, not the cache, reports the bad program
}

// TryReceive never waits: a hit is at hand at once, a miss only once the inner evaluator has it
TEST(CachedEvaluator, TryReceiveGivesHitsAtOnceAndMissesWhenTheInnerHasThem) {
  CountingEvaluator inner;
  CachedEvaluator cache(inner, Controller(), 10);
  cache.Submit(1, kWalk);
  EXPECT_FALSE(cache.TryReceive().has_value());  // CountingEvaluator cannot tell: it has none at hand
  EXPECT_EQ(cache.Receive().id, 1u);
  cache.Submit(2, kWalk);
  const std::optional<EvalOutcome> hit = cache.TryReceive();
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->id, 2u);
  EXPECT_EQ(hit->result.steps, 0);
  EXPECT_FALSE(cache.TryReceive().has_value());
  EXPECT_EQ(inner.submitted, 1);
}

}  // namespace
}  // namespace sigel::eval
