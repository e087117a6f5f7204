// Counts heap allocations around an episode: after the first run has sized the buffers, a run
// allocates nothing (MuJoCo: "zero memory allocations after initialization").
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "sigel/common/rng.h"
#include "sigel/sim/episode.h"
#include "sigel/vm/program_generator.h"
#include "tests/sim/sim_test_util.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

// these replace the global pair; gcc cannot see that the builtin new it inlines is this one
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace sigel::sim {
namespace {

TEST(EpisodeAllocations, NoneInsideTheStepLoop) {
  const Robot robot = testing::LoadBuiltin("quadruped");
  vm::ControllerDef controller;
  Rng rng(5);
  const vm::DecodedProgram program = vm::Decode(vm::RandomProgram(controller.language, 300, 300, rng), controller);
  Episode episode(robot);
  SimulationDef sim;
  sim.duration = 5.0;
  for (FitnessFunction f : {FitnessFunction::kNiceWalking, FitnessFunction::kDistance, FitnessFunction::kRealSpeed,
                            FitnessFunction::kForce, FitnessFunction::kAdaptive}) {
    FitnessDef fitness;
    fitness.function = f;
    episode.Run(robot, program, sim, fitness);  // sizes the buffers
    const long before = allocations.load();
    const EpisodeResult r = episode.Run(robot, program, sim, fitness);
    EXPECT_EQ(allocations.load() - before, 0) << FitnessName(f);
    EXPECT_GT(r.steps, 100);
  }
  // the counter does count: a vector allocates
  const long before = allocations.load();
  std::vector<int> v(10);
  EXPECT_GT(allocations.load() - before, 0);
}

}  // namespace
}  // namespace sigel::sim
