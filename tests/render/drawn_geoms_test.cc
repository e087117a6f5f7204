#include "sigel/render/drawn_geoms.h"

#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <vector>

#include "tests/sim/sim_test_util.h"

namespace sigel::render {
namespace {

TEST(DrawnGeoms, BodiesWithoutVisualGeomsAreDrawnByTheirCollisionGeoms) {
  const sim::ModelPtr m = sim::testing::LoadInline(R"(<mujoco>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <geom type="box" size="1 1 1" pos="0 0 -3" group="3"/>
    <body name="shown" pos="0 0 1">
      <geom type="sphere" size="0.1" group="2"/>
      <geom type="sphere" size="0.1" group="3"/>
      <body name="collision_only" pos="0 0 1">
        <geom type="sphere" size="0.1" group="3"/>
        <geom type="sphere" size="0.1" group="4"/>
      </body>
    </body>
  </worldbody>
</mujoco>)");
  ASSERT_TRUE(m);
  // the floor; the world's own hidden box stays hidden; a visual body keeps its collision geom
  // hidden; a body with collision geoms only shows them all
  EXPECT_EQ(DrawnGeoms(*m), (std::vector<char>{1, 0, 1, 0, 1, 1}));
}

}  // namespace
}  // namespace sigel::render
