#include "sigel/sigel13/rrb_mjcf.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <tinyxml2.h>

#include "sigel/common/error.h"
#include "sigel/sigel13/vrml_mesh.h"

namespace sigel::sigel13 {

namespace {

using Vec = std::array<double, 3>;
using Mat = std::array<Vec, 3>;  // rows

Vec Sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec Add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec Scale(const Vec& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double Dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec Cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Norm(const Vec& a) { return std::sqrt(Dot(a, a)); }
Vec Apply(const Mat& m, const Vec& v) { return {Dot(m[0], v), Dot(m[1], v), Dot(m[2], v)}; }
Mat Transpose(const Mat& m) {
  Mat t{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) t[i][j] = m[j][i];
  }
  return t;
}
Mat Mul(const Mat& a, const Mat& b) {
  Mat out{};
  const Mat bt = Transpose(b);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) out[i][j] = Dot(a[i], bt[j]);
  }
  return out;
}
constexpr Mat kIdentity = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

// a coordinate bound far beyond any robot, so that sums and products stay exact enough
constexpr double kMaxCoordinate = 1e6;

// rotation by `angle` about the unit vector `u` (Rodrigues)
Mat Rotation(const Vec& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), k = 1.0 - c;
  return {{{c + u[0] * u[0] * k, u[0] * u[1] * k - u[2] * s, u[0] * u[2] * k + u[1] * s},
           {u[1] * u[0] * k + u[2] * s, c + u[1] * u[1] * k, u[1] * u[2] * k - u[0] * s},
           {u[2] * u[0] * k - u[1] * s, u[2] * u[1] * k + u[0] * s, c + u[2] * u[2] * k}}};
}

// MuJoCo's (w, x, y, z) quaternion of a rotation matrix
std::array<double, 4> Quaternion(const Mat& m) {
  std::array<double, 9> rows{};
  for (std::size_t i = 0; i < 9; ++i) rows[i] = m[i / 3][i % 3];
  std::array<double, 4> q{};
  mju_mat2Quat(q.data(), rows.data());
  return q;
}

// SIGEL's frame has y up; MuJoCo's z: (x, y, z) -> (x, -z, y), as SIGEL's DynaMechs mapping
Vec ToMujoco(const Vec& v) { return {v[0], -v[2], v[1]}; }

std::string Num(double v) { return fmt::format("{:.9g}", std::abs(v) < 1e-12 ? 0.0 : v); }
std::string Vec3(const Vec& v) { return fmt::format("{} {} {}", Num(v[0]), Num(v[1]), Num(v[2])); }

struct Pose {
  Mat r = kIdentity;  // link coordinates -> world
  Vec t{};
};

// a joint side as an axis frame in its link's coordinates: the base point, the axis and the hand
// direction (perpendicular to the axis)
struct AxisFrame {
  Vec base{}, axis{}, hand{};
  Mat Columns() const {  // columns axis, hand, axis x hand
    const Vec third = Cross(axis, hand);
    return {{{axis[0], hand[0], third[0]}, {axis[1], hand[1], third[1]}, {axis[2], hand[2], third[2]}}};
  }
};

class Assembler {
 public:
  Assembler(const RrbRobot& robot, const std::string& path)
      : robot_(robot), path_(path), dir_(std::filesystem::absolute(path).parent_path()) {}

  RrbMjcf Run() {
    RrbMjcf out;
    out.not_reproduced = robot_.not_reproduced;
    PlaceLinks();
    tinyxml2::XMLDocument doc;
    tinyxml2::XMLElement* root = doc.NewElement("mujoco");
    doc.InsertEndChild(root);
    root->SetAttribute("model", std::filesystem::path(path_).stem().string().c_str());
    tinyxml2::XMLElement* compiler = root->InsertNewChildElement("compiler");
    compiler->SetAttribute("angle", "radian");
    compiler->SetAttribute("exactmeshinertia", "true");  // SIGEL integrates each mesh exactly (Mirtich)
    // SIGEL's viscous joint friction (JOINTFRICTIONU_C 0.35 in every shipped experiment)
    tinyxml2::XMLElement* defaults = root->InsertNewChildElement("default");
    defaults->InsertNewChildElement("joint")->SetAttribute("damping", "0.35");
    // no link-link collision in SIGEL: robot geoms (type 2) touch only the floor (affinity 1)
    tinyxml2::XMLElement* geom_default = defaults->InsertNewChildElement("geom");
    geom_default->SetAttribute("contype", "2");
    geom_default->SetAttribute("conaffinity", "1");
    WriteAssets(root);
    tinyxml2::XMLElement* world = root->InsertNewChildElement("worldbody");
    tinyxml2::XMLElement* floor = world->InsertNewChildElement("geom");
    floor->SetAttribute("name", "floor");
    floor->SetAttribute("type", "plane");
    floor->SetAttribute("size", "50 50 0.1");
    floor->SetAttribute("contype", "1");
    floor->SetAttribute("conaffinity", "1");
    floor->SetAttribute("rgba", "0.8 0.8 0.8 1");
    WriteBody(world, torso_, -1);
    WriteActuators(root);
    WriteChannels(root);
    tinyxml2::XMLPrinter printer;
    doc.Print(&printer);
    out.xml = fmt::format("<!-- converted by sigel from {} (a SIGEL 1.3 robot; docs/sigel13.md) -->\n{}",
                          std::filesystem::path(path_).filename().string(), printer.CStr());
    out.not_reproduced.insert(out.not_reproduced.end(), notes_.begin(), notes_.end());
    out.sources.push_back(path_);
    for (const auto& [file, mesh] : meshes_) out.sources.push_back(file);
    return out;
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw InputError(fmt::format("{}:{}: {}", path_, line, message));
  }

  int LinkIndex(const std::string& name) const {
    for (std::size_t i = 0; i < robot_.links.size(); ++i) {
      if (robot_.links[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }

  Vec Point(const RrbLink& link, const std::string& name) const {
    for (const auto& [n, p] : link.points) {
      if (n == name) return ToMujoco(p);
    }
    return {};  // ParseRrb checked every point
  }

  AxisFrame Frame(const RrbJoint& j, const RrbSide& side) const {
    const RrbLink& link = robot_.links[static_cast<std::size_t>(LinkIndex(side.link))];
    AxisFrame f;
    f.base = Point(link, side.base);
    const Vec axis = Sub(Point(link, side.dir), f.base);
    if (Norm(axis) < 1e-12) {
      Fail(j.line, fmt::format("joint {}: points {} and {} of link {} coincide, so they give no axis", j.name,
                               side.base, side.dir, side.link));
    }
    f.axis = Scale(axis, 1.0 / Norm(axis));
    const Vec h = Sub(Point(link, side.hand), f.base);
    const Vec perpendicular = Sub(h, Scale(f.axis, Dot(h, f.axis)));
    if (Norm(perpendicular) < 1e-9) {
      Fail(j.line, fmt::format("joint {}: point {} of link {} lies on the joint's axis, so it gives no zero direction",
                               j.name, side.hand, side.link));
    }
    f.hand = Scale(perpendicular, 1.0 / Norm(perpendicular));
    return f;
  }

  // every link's pose at the joints' initial angles, the torso at the origin; then lifted so
  // that the lowest vertex touches the floor
  void PlaceLinks() {
    const std::size_t n = robot_.links.size();
    poses_.assign(n, Pose{});
    parent_joint_.assign(n, -1);
    parent_link_.assign(n, -1);
    std::vector<bool> placed(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      if (robot_.links[i].torso) torso_ = static_cast<int>(i);
    }
    placed[static_cast<std::size_t>(torso_)] = true;
    std::vector<int> order = {torso_};
    for (std::size_t k = 0; k < order.size(); ++k) {
      const int parent = order[k];
      for (std::size_t ji = 0; ji < robot_.joints.size(); ++ji) {
        const RrbJoint& j = robot_.joints[ji];
        const int a = LinkIndex(j.a.link), b = LinkIndex(j.b.link);
        if (a != parent && b != parent) continue;
        const bool forward = a == parent;
        const int child = forward ? b : a;
        if (child == parent) Fail(j.line, fmt::format("joint {}: joins link {} to itself", j.name, j.a.link));
        if (placed[static_cast<std::size_t>(child)]) {
          if (parent_joint_[static_cast<std::size_t>(child)] == static_cast<int>(ji) ||
              parent_joint_[static_cast<std::size_t>(parent)] == static_cast<int>(ji)) {
            continue;  // the joint that placed this link, seen from its child
          }
          Fail(j.line, fmt::format("joint {}: link {} is already joined to the torso another way (SIGEL allows no "
                                   "closed loops)",
                                   j.name, robot_.links[static_cast<std::size_t>(child)].name));
        }
        Attach(ji, parent, child, forward);
        placed[static_cast<std::size_t>(child)] = true;
        order.push_back(child);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!placed[i]) {
        Fail(robot_.links[i].line, fmt::format("link {}: no joint connects it to the torso {}", robot_.links[i].name,
                                               robot_.links[static_cast<std::size_t>(torso_)].name));
      }
    }
    // meshes, and the lift that stands the robot on the floor
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const TriangleMesh& m = Mesh(robot_.links[i]);
      for (const auto& v : m.vertices) {
        lowest = std::min(lowest, Add(Apply(poses_[i].r, ToMujoco(v)), poses_[i].t)[2]);
      }
    }
    lift_ = std::isfinite(lowest) ? -lowest : 0.0;
  }

  void Attach(std::size_t joint, int parent, int child, bool forward) {
    const RrbJoint& j = robot_.joints[joint];
    const AxisFrame p = Frame(j, forward ? j.a : j.b);
    const AxisFrame c = Frame(j, forward ? j.b : j.a);
    const double sign = forward ? 1.0 : -1.0;  // the angle turns side a's hand into side b's
    const bool slide = j.kind == RrbJointKind::kTranslational;
    const Pose& pp = poses_[static_cast<std::size_t>(parent)];
    // in the parent's coordinates: the child's axis frame onto the parent's, turned by the angle
    const Mat turn = slide ? kIdentity : Rotation(p.axis, -sign * j.init * std::numbers::pi / 180.0);
    const Mat relative = Mul(Mul(turn, p.Columns()), Transpose(c.Columns()));
    const Vec along = slide ? Scale(p.axis, -sign * j.init) : Vec{};  // a slide as the turn
    Pose& cp = poses_[static_cast<std::size_t>(child)];
    cp.r = Mul(pp.r, relative);
    const Vec anchor = Add(Apply(pp.r, Add(p.base, along)), pp.t);  // world position of the child's base
    cp.t = Sub(anchor, Apply(cp.r, c.base));
    parent_joint_[static_cast<std::size_t>(child)] = static_cast<int>(joint);
    parent_link_[static_cast<std::size_t>(child)] = parent;
    child_frame_[joint] = c;
    child_sign_[joint] = sign;
  }

  const TriangleMesh& Mesh(const RrbLink& link) {
    const std::string file = (dir_ / link.geometry).lexically_normal().string();
    auto it = meshes_.find(file);
    if (it != meshes_.end()) return it->second;
    if (!std::filesystem::exists(file)) Fail(link.line, fmt::format("link {}: no mesh file {}", link.name, file));
    TriangleMesh m;
    try {
      m = ReadVrmlMesh(file);
    } catch (const InputError& e) {
      Fail(link.line, fmt::format("link {}: {}", link.name, e.what()));
    }
    if (m.triangles.size() < 4) {
      Fail(link.line, fmt::format("link {}: {} has {} triangles; a body needs a closed mesh", link.name, file,
                                  m.triangles.size()));
    }
    // sizes SIGEL's robots never approach, and a volume to give the body its mass
    for (const auto& v : m.vertices) {
      for (double c : v) {
        if (!(std::abs(c) <= kMaxCoordinate)) {
          Fail(link.line,
               fmt::format("link {}: {} has a coordinate {} beyond ±{}", link.name, file, c, kMaxCoordinate));
        }
      }
    }
    double volume = 0.0;  // signed, by the divergence theorem: positive for outward faces
    for (const auto& t : m.triangles) {
      const Vec& a = m.vertices[static_cast<std::size_t>(t[0])];
      const Vec& b = m.vertices[static_cast<std::size_t>(t[1])];
      const Vec& c = m.vertices[static_cast<std::size_t>(t[2])];
      volume += Dot(a, Cross(b, c)) / 6.0;
    }
    double extent = 0.0;
    for (const auto& v : m.vertices) extent = std::max(extent, Norm(Sub(v, m.vertices.front())));
    if (!(std::abs(volume) > 1e-9 * extent * extent * extent) || extent == 0.0) {
      Fail(link.line, fmt::format("link {}: {} encloses no volume (flat, or its faces do not close), so it has no mass",
                                  link.name, file));
    }
    // faces wound inward throughout: the same solid, turned outward for MuJoCo
    if (volume < 0.0) {
      for (auto& t : m.triangles) std::swap(t[1], t[2]);
    }
    mesh_names_[file] = fmt::format("mesh{}_{}", meshes_.size(), std::filesystem::path(file).stem().string());
    return meshes_.emplace(file, std::move(m)).first->second;
  }

  void WriteAssets(tinyxml2::XMLElement* root) {
    tinyxml2::XMLElement* asset = root->InsertNewChildElement("asset");
    for (const auto& [file, m] : meshes_) {
      std::string vertex, face;
      for (const auto& v : m.vertices) {
        if (!vertex.empty()) vertex += ' ';
        vertex += Vec3(ToMujoco(v));
      }
      for (const auto& t : m.triangles) face += fmt::format("{}{} {} {}", face.empty() ? "" : " ", t[0], t[1], t[2]);
      tinyxml2::XMLElement* mesh = asset->InsertNewChildElement("mesh");
      mesh->SetAttribute("name", mesh_names_.at(file).c_str());
      mesh->SetAttribute("vertex", vertex.c_str());
      mesh->SetAttribute("face", face.c_str());
    }
  }

  const RrbMaterial& Material(const RrbLink& link) const {
    return *std::find_if(robot_.materials.begin(), robot_.materials.end(),
                         [&](const RrbMaterial& m) { return m.name == link.material; });
  }

  void WriteBody(tinyxml2::XMLElement* parent_element, int link, int parent) {
    const RrbLink& l = robot_.links[static_cast<std::size_t>(link)];
    tinyxml2::XMLElement* body = parent_element->InsertNewChildElement("body");
    body->SetAttribute("name", l.name.c_str());
    const Pose& pose = poses_[static_cast<std::size_t>(link)];
    if (parent < 0) {
      body->SetAttribute("pos", Vec3({pose.t[0], pose.t[1], pose.t[2] + lift_}).c_str());
      body->InsertNewChildElement("freejoint")->SetAttribute("name", "sigel_base");
    } else {
      const Pose& pp = poses_[static_cast<std::size_t>(parent)];
      const Mat rt = Transpose(pp.r);
      const auto q = Quaternion(Mul(rt, pose.r));
      body->SetAttribute("pos", Vec3(Apply(rt, Sub(pose.t, pp.t))).c_str());
      body->SetAttribute("quat", fmt::format("{} {} {} {}", Num(q[0]), Num(q[1]), Num(q[2]), Num(q[3])).c_str());
      WriteJoint(body, static_cast<std::size_t>(parent_joint_[static_cast<std::size_t>(link)]));
    }
    const std::string file = (dir_ / l.geometry).lexically_normal().string();
    const RrbMaterial& material = Material(l);
    tinyxml2::XMLElement* geom = body->InsertNewChildElement("geom");
    geom->SetAttribute("name", (l.name + "_geom").c_str());
    geom->SetAttribute("type", "mesh");
    geom->SetAttribute("mesh", mesh_names_.at(file).c_str());
    geom->SetAttribute("density", Num(material.density).c_str());
    geom->SetAttribute(
        "rgba",
        fmt::format("{} {} {} 1", Num(material.colour[0]), Num(material.colour[1]), Num(material.colour[2])).c_str());
    for (std::size_t k = 0; k < robot_.links.size(); ++k) {
      if (parent_link_[k] == link) WriteBody(body, static_cast<int>(k), link);
    }
  }

  // the hinge in the child's coordinates. Its angle runs opposite to the .rrb's degrees, as
  // DynaMechs' does in SIGEL (docs/sigel13.md#joint-angles): a positive torque lowers the .rrb angle, and a
  // reading of 0 is the joint at its `maximal` angle
  void WriteJoint(tinyxml2::XMLElement* body, std::size_t joint) {
    const RrbJoint& j = robot_.joints[joint];
    const AxisFrame& c = child_frame_.at(joint);
    const double sign = child_sign_.at(joint);
    const bool slide = j.kind == RrbJointKind::kTranslational;
    const double unit = slide ? 1.0 : std::numbers::pi / 180.0;
    tinyxml2::XMLElement* e = body->InsertNewChildElement("joint");
    e->SetAttribute("name", j.name.c_str());
    e->SetAttribute("type", slide ? "slide" : "hinge");
    e->SetAttribute("pos", Vec3(c.base).c_str());
    e->SetAttribute("axis", Vec3(Scale(c.axis, sign)).c_str());
    e->SetAttribute("ref", Num(-j.init * unit).c_str());
    if (j.minimal == j.maximal) {
      e->SetAttribute("limited", "false");  // SIGEL: equal limits mean an unlimited joint
    } else {
      e->SetAttribute("limited", "true");
      e->SetAttribute("range", fmt::format("{} {}", Num(-std::max(j.minimal, j.maximal) * unit),
                                           Num(-std::min(j.minimal, j.maximal) * unit))
                                   .c_str());
      if (j.init < std::min(j.minimal, j.maximal) || j.init > std::max(j.minimal, j.maximal)) {
        notes_.push_back(fmt::format("{}:{}: joint {}: init {} lies outside [{}, {}]; MuJoCo's limit pushes it back",
                                     path_, j.line, j.name, j.init, j.minimal, j.maximal));
      }
    }
  }

  void WriteActuators(tinyxml2::XMLElement* root) {
    if (robot_.drives.empty()) return;
    tinyxml2::XMLElement* actuators = root->InsertNewChildElement("actuator");
    for (const RrbDrive& d : robot_.drives) {
      tinyxml2::XMLElement* motor = actuators->InsertNewChildElement("motor");
      motor->SetAttribute("name", d.name.c_str());
      motor->SetAttribute("joint", d.joint.c_str());
      motor->SetAttribute("gear", Num(d.maximal_force).c_str());
      motor->SetAttribute("ctrllimited", "true");
      motor->SetAttribute("ctrlrange", "-1 1");
      if (d.minimal_force > 0.0) {
        notes_.push_back(
            fmt::format("{}:{}: drive {}: minimalforce {} not reproduced (SIGEL ignores a command weaker than it; "
                        "sigel applies it)",
                        path_, d.line, d.name, d.minimal_force));
      }
    }
  }

  void WriteChannels(tinyxml2::XMLElement* root) {
    std::string channels;
    for (const RrbSensor& s : robot_.sensors) {
      channels += fmt::format("{}{}:{}", channels.empty() ? "" : " ", sigel13::Name(s.kind), s.target);
      if (s.kind == RrbSensorKind::kPitch || s.kind == RrbSensorKind::kRoll) {
        notes_.push_back(
            fmt::format("{}:{}: sensor {}: {} by sigel's formula (SIGEL reads acos or asin of one "
                        "entry of the orientation matrix, its pitch only in the upper half)",
                        path_, s.line, s.name, sigel13::Name(s.kind)));
      }
    }
    if (channels.empty()) channels = "none";
    tinyxml2::XMLElement* text = root->InsertNewChildElement("custom")->InsertNewChildElement("text");
    text->SetAttribute("name", kChannelsText);
    text->SetAttribute("data", channels.c_str());
  }

  const RrbRobot& robot_;
  const std::string& path_;
  std::filesystem::path dir_;
  int torso_ = 0;
  std::vector<Pose> poses_;
  std::vector<int> parent_joint_;  // per link: the joint to its parent, -1 for the torso
  std::vector<int> parent_link_;
  std::map<std::size_t, AxisFrame> child_frame_;
  std::map<std::size_t, double> child_sign_;
  std::map<std::string, TriangleMesh> meshes_;
  std::map<std::string, std::string> mesh_names_;
  std::vector<std::string> notes_;
  double lift_ = 0.0;
};

}  // namespace

bool IsRrbPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".rrb";
}

RrbMjcf ConvertRrb(const RrbRobot& robot, const std::string& rrb_path) { return Assembler(robot, rrb_path).Run(); }

RrbMjcf ReadRrbAsMjcf(const std::string& rrb_path) { return ConvertRrb(ReadRrb(rrb_path), rrb_path); }

}  // namespace sigel::sigel13
