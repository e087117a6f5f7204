#include "sigel/server/scene_export.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstddef>
#include <string>

#include <fmt/format.h>

#include "sigel/render/drawn_geoms.h"

namespace sigel::server {

namespace {

// poses and colours to 6 decimals: shorter JSON, far below what a screen shows
double Round(double v) { return std::round(v * 1e6) / 1e6; }

nlohmann::json Vec(const mjtNum* v, int n) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < n; ++i) out.push_back(Round(v[i]));
  return out;
}

const char* GeomTypeName(int type) {
  switch (type) {
    case mjGEOM_PLANE:
      return "plane";
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_MESH:
      return "mesh";
    default:
      return nullptr;  // height fields and anything newer: not drawn
  }
}

}  // namespace

nlohmann::json SceneGeometry(const sim::Robot& robot) {
  const mjModel& m = robot.model();
  nlohmann::json bodies = nlohmann::json::array();
  for (int b = 1; b < m.nbody; ++b) {
    const char* name = mj_id2name(&m, mjOBJ_BODY, b);
    bodies.push_back(
        {{"name", name != nullptr ? std::string(name) : fmt::format("body{}", b)}, {"parent", m.body_parentid[b] - 1}});
  }
  nlohmann::json geoms = nlohmann::json::array();
  const std::vector<char> drawn = render::DrawnGeoms(m);
  for (int g = 0; g < m.ngeom; ++g) {
    const char* type = GeomTypeName(m.geom_type[g]);
    if (type == nullptr || drawn[static_cast<std::size_t>(g)] == 0) continue;
    // as MuJoCo draws it: a material's colour unless the geom sets its own
    const float* rgba = m.geom_rgba + 4 * g;
    const int mat = m.geom_matid[g];
    const bool default_rgba = rgba[0] == 0.5f && rgba[1] == 0.5f && rgba[2] == 0.5f && rgba[3] == 1.0f;
    if (mat >= 0 && default_rgba) rgba = m.mat_rgba + 4 * mat;
    nlohmann::json colour = nlohmann::json::array();
    for (int k = 0; k < 4; ++k) colour.push_back(Round(rgba[k]));
    geoms.push_back({{"body", m.geom_bodyid[g] - 1},
                     {"type", type},
                     {"size", Vec(m.geom_size + 3 * g, 3)},
                     {"pos", Vec(m.geom_pos + 3 * g, 3)},
                     {"quat", Vec(m.geom_quat + 4 * g, 4)},
                     {"rgba", colour},
                     {"mesh", m.geom_type[g] == mjGEOM_MESH ? m.geom_dataid[g] : -1}});
  }
  nlohmann::json meshes = nlohmann::json::array();
  for (int i = 0; i < m.nmesh; ++i) {
    std::vector<double> vertices;
    const int v0 = m.mesh_vertadr[i];
    for (int v = 0; v < 3 * m.mesh_vertnum[i]; ++v) vertices.push_back(Round(m.mesh_vert[3 * v0 + v]));
    std::vector<int> faces;
    const int f0 = m.mesh_faceadr[i];
    // face indices count from the mesh's first vertex
    for (int f = 0; f < 3 * m.mesh_facenum[i]; ++f) faces.push_back(m.mesh_face[3 * f0 + f]);
    meshes.push_back({{"vertices", vertices}, {"faces", faces}});
  }
  return {{"bodies", bodies}, {"geoms", geoms}, {"meshes", meshes}};
}

nlohmann::json SceneFrames(const sim::Robot& robot, const sim::Trajectory& trajectory) {
  const auto nb = static_cast<std::size_t>(robot.model().nbody - 1);
  const std::vector<double>& poses = trajectory.poses();
  nlohmann::json t = nlohmann::json::array();
  nlohmann::json pos = nlohmann::json::array();
  nlohmann::json quat = nlohmann::json::array();
  for (std::size_t f = 0; f < trajectory.frames(); ++f) {
    t.push_back(Round(trajectory.frame_times()[f]));
    nlohmann::json fp = nlohmann::json::array();
    nlohmann::json fq = nlohmann::json::array();
    for (std::size_t b = 0; b < nb; ++b) {
      const double* p = poses.data() + (f * nb + b) * 7;
      fp.push_back({Round(p[0]), Round(p[1]), Round(p[2])});
      fq.push_back({Round(p[3]), Round(p[4]), Round(p[5]), Round(p[6])});
    }
    pos.push_back(std::move(fp));
    quat.push_back(std::move(fq));
  }
  return {{"t", t}, {"pos", pos}, {"quat", quat}};
}

nlohmann::json SceneTrace(const sim::Robot& robot, const sim::Trajectory& trajectory) {
  nlohmann::json sensor_names = nlohmann::json::array();
  for (const sim::SensorChannel& c : robot.channels()) sensor_names.push_back(c.name);
  nlohmann::json actuator_names = nlohmann::json::array();
  for (const sim::ActuatorInfo& a : robot.actuators()) actuator_names.push_back(a.name);
  const std::size_t ns = robot.channels().size();
  const auto nu = static_cast<std::size_t>(robot.model().nu);
  const std::vector<double>& steps = trajectory.step_times();
  const std::vector<double>& frames = trajectory.frame_times();
  nlohmann::json t = nlohmann::json::array();
  nlohmann::json sensors = nlohmann::json::array();
  nlohmann::json controls = nlohmann::json::array();
  // frames were taken at some of the traced rows: walk both in time order
  std::size_t row = 0;
  for (double ft : frames) {
    while (row < steps.size() && steps[row] + 1e-12 < ft) ++row;
    if (row >= steps.size()) break;
    t.push_back(Round(steps[row]));
    nlohmann::json s = nlohmann::json::array();
    for (std::size_t k = 0; k < ns; ++k) s.push_back(Round(trajectory.sensors()[row * ns + k]));
    nlohmann::json c = nlohmann::json::array();
    for (std::size_t k = 0; k < nu; ++k) c.push_back(Round(trajectory.controls()[row * nu + k]));
    sensors.push_back(std::move(s));
    controls.push_back(std::move(c));
  }
  return {{"t", t},
          {"sensors", sensors},
          {"controls", controls},
          {"sensor_names", sensor_names},
          {"actuator_names", actuator_names}};
}

}  // namespace sigel::server
