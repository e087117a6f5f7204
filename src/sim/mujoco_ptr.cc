#include "sigel/sim/mujoco_ptr.h"

#include <mujoco/mujoco.h>

namespace sigel::sim {

void ModelDeleter::operator()(mjModel* m) const { mj_deleteModel(m); }
void DataDeleter::operator()(mjData* d) const { mj_deleteData(d); }

DataPtr MakeData(const mjModel& m) { return DataPtr(mj_makeData(&m)); }

}  // namespace sigel::sim
