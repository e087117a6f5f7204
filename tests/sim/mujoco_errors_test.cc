// MuJoCo's errors come back to the guard by longjmp, nested guards each catch their own, and an
// unguarded error (MuJoCo's compiler only) still throws rather than ending the process.
#include "sigel/sim/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <string>

#include <gtest/gtest.h>

namespace sigel::sim {
namespace {

TEST(MujocoErrors, AnErrorInAGuardedCallReturnsToTheGuard) {
  InstallMujocoHandlers();
  int reached = 0;
  auto fails = [&reached] {
    ++reached;
    mju_error("deliberate");
    reached += 100;  // never runs
  };
  EXPECT_FALSE(GuardMujoco(fails));
  EXPECT_EQ(reached, 1);
  EXPECT_EQ(LastMujocoError(), "MuJoCo: deliberate");
  auto works = [&reached] { reached = 7; };
  EXPECT_TRUE(GuardMujoco(works));
  EXPECT_EQ(reached, 7);
}

TEST(MujocoErrors, NestedGuardsEachCatchTheirOwn) {
  InstallMujocoHandlers();
  bool inner_failed = false;
  bool after_inner = false;
  auto outer = [&] {
    auto inner = [] { mju_error("inner"); };
    inner_failed = !GuardMujoco(inner);
    after_inner = true;
    mju_error("outer");
  };
  EXPECT_FALSE(GuardMujoco(outer));
  EXPECT_TRUE(inner_failed);
  EXPECT_TRUE(after_inner);
  EXPECT_EQ(LastMujocoError(), "MuJoCo: outer");
}

TEST(MujocoErrors, UnguardedErrorsThrow) {
  InstallMujocoHandlers();
  EXPECT_THROW(mju_error("unguarded"), MujocoError);
  // and a guard afterwards still works: the throw left no guard behind
  auto fails = [] { mju_error("again"); };
  EXPECT_FALSE(GuardMujoco(fails));
}

}  // namespace
}  // namespace sigel::sim
