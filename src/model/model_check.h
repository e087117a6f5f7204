// What makes a model unsimulable, checked around MuJoCo's compiler (private to sim). MuJoCo
// 2.2.2 compiles a model whose gravity, gear or mass is nan or inf, and every episode then ends
// after a step with fitness 0; it takes a nan position or mass as "unset" and silently puts a
// default (a mass from the density) in its place; and it opens every file a model names, a FIFO
// included, which blocks for ever.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace sigel::model {

// Before MuJoCo reads the MJCF or URDF file `path`: every file it would open (includes, meshes,
// textures, height fields, skins) that exists is a regular file, and no number in any attribute
// (of the model or of an included file) is nan or inf. InputError, e.g.
// `robot.xml:7: geom "foot": mass is nan, not a finite number (...)` or
// `robot.xml: parts/leg.xml: is not a regular file (a device, FIFO or socket), not ...`.
// A file that does not parse is left to MuJoCo to report.
void CheckModelSource(const std::string& path);

// After MuJoCo compiled a model (and after sigel prepared it): every number that drives the
// simulation is finite (options, bodies, joints, geoms, sites, tendons, actuators, equality
// constraints, qpos0, keyframes). InputError `robot.xml: body "leg": mass is inf`.
void CheckModelNumbers(const mjModel& m, const std::string& path);

}  // namespace sigel::model
