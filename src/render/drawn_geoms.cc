#include "sigel/render/drawn_geoms.h"

#include <mujoco/mujoco.h>

#include <cstddef>

namespace sigel::render {

std::vector<char> DrawnGeoms(const mjModel& m) {
  const auto ngeom = static_cast<std::size_t>(m.ngeom);
  auto body = [&m](std::size_t g) { return static_cast<std::size_t>(m.geom_bodyid[g]); };
  std::vector<char> shown(static_cast<std::size_t>(m.nbody), 0);
  for (std::size_t g = 0; g < ngeom; ++g) {
    if (m.geom_group[g] < kShownGeomGroups) shown[body(g)] = 1;
  }
  std::vector<char> drawn(ngeom, 0);
  for (std::size_t g = 0; g < ngeom; ++g) {
    drawn[g] = m.geom_group[g] < kShownGeomGroups || (body(g) != 0 && shown[body(g)] == 0) ? 1 : 0;
  }
  return drawn;
}

}  // namespace sigel::render
