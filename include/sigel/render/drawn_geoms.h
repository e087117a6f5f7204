// Which geoms a picture of a model shows: the renderer's frames and the dashboard's 3D scene
// agree on it.
#pragma once

#include <vector>

#include "sigel/sim/mujoco_types.h"

namespace sigel::render {

// MuJoCo's default visual options (mjv_defaultOption) draw geom groups 0 .. kShownGeomGroups - 1
inline constexpr int kShownGeomGroups = 3;

// the geoms a picture draws (1 per geom): those in the shown groups, and every geom of a body
// (not the world) with none there, so that a model shipped without a body's visual mesh shows
// that body by its collision shapes instead of leaving a hole
std::vector<char> DrawnGeoms(const mjModel& m);

}  // namespace sigel::render
