// MuJoCo's model and data, declared as <mujoco/mujoco.h> declares them, so that our public
// headers need not include it: a caller of the store, the evolution or the experiment engine
// never sees MuJoCo. Sources that use MuJoCo include <mujoco/mujoco.h> themselves.
#pragma once

struct mjModel_;
struct mjData_;
typedef struct mjModel_ mjModel;  // NOLINT(modernize-use-using): the same declaration as MuJoCo's
typedef struct mjData_ mjData;    // NOLINT(modernize-use-using)
