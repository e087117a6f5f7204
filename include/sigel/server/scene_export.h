// A robot's compiled model and an episode's recording as the JSON the dashboard's 3D replay
// draws (docs/dashboard-api.md, replay): geometry once (bodies, geoms, meshes), then body poses
// per frame and the SENSE/MOVE trace sampled at the frame rate. MuJoCo stays inside the source.
#pragma once

#include <nlohmann/json.hpp>

#include "sigel/sim/episode.h"
#include "sigel/sim/robot.h"
#include "sigel/sim/trajectory.h"

namespace sigel::server {

// {bodies: [{name, parent}], geoms: [{body, type, size, pos, quat, rgba, mesh}], meshes: [...]}:
// the world is left out of the bodies (its geoms hang from body -1); the geoms are those a picture
// draws (render::DrawnGeoms: groups 0 to 2, and a body's geoms in higher groups where it has none
// there), less height fields
nlohmann::json SceneGeometry(const sim::Robot& robot);

// {t, pos, quat} of every frame, and {t, sensors, controls, sensor_names, actuator_names}
// of the traced rows at the frame times; the trajectory must have been recorded with a trace
nlohmann::json SceneFrames(const sim::Robot& robot, const sim::Trajectory& trajectory);
nlohmann::json SceneTrace(const sim::Robot& robot, const sim::Trajectory& trajectory);

}  // namespace sigel::server
