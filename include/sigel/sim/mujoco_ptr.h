// Owning pointers to MuJoCo's model and data, the one way sigel holds them; like
// mujoco_types.h, free of <mujoco/mujoco.h> (the deleters are defined in src/sim/mujoco_ptr.cc).
#pragma once

#include <memory>

#include "sigel/sim/mujoco_types.h"

namespace sigel::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const;  // mj_deleteModel
};
struct DataDeleter {
  void operator()(mjData* d) const;  // mj_deleteData
};

using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// mj_makeData for m; null where MuJoCo could not allocate it (the caller says whose data it was)
DataPtr MakeData(const mjModel& m);

}  // namespace sigel::sim
