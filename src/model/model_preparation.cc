#include "src/model/model_preparation.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "sigel/sim/mujoco_errors.h"
#include "sigel/sigel13/rrb_mjcf.h"
#include "src/model/model_check.h"

namespace sigel::model {

using sim::AddedActuators;
using sim::DataPtr;
using sim::MakeData;
using sim::ModelPtr;
using sim::GuardMujoco;
using sim::LastMujocoError;
using sim::MujocoError;
using sim::RobotDef;
using sigel13::IsRrbPath;
using sigel13::RrbMjcf;

namespace {

// mj_loadXML with MuJoCo's errors turned into InputError naming the file
ModelPtr LoadXml(const std::string& path, const std::string& shown_path, const mjVFS* vfs) {
  std::array<char, 1024> error{};
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(path.c_str(), vfs, error.data(), static_cast<int>(error.size()));
  } catch (const MujocoError& e) {
    throw InputError(fmt::format("{}: {}", shown_path, e.what()));
  }
  if (m == nullptr) {
    // MuJoCo's message spans lines: keep it on one, its parts joined by "; "
    std::string message;
    std::istringstream lines(error.data());
    for (std::string line; std::getline(lines, line);) {
      while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
      if (line.empty()) continue;
      if (!message.empty()) message += "; ";
      message += line;
    }
    throw InputError(fmt::format("{}: MuJoCo cannot load the model: {}", shown_path, message));
  }
  return ModelPtr(m);
}

// the bodies that the actuators move (through joints, tendons' joints, sites or bodies); in a
// model without actuators, those of every hinge and slide joint, which get actuators
std::vector<int> DrivenBodies(const mjModel& m) {
  std::vector<int> bodies;
  if (m.nu == 0) {
    for (int j = 0; j < m.njnt; ++j) {
      if (IsHingeOrSlide(m, j)) bodies.push_back(m.jnt_bodyid[j]);
    }
    return bodies;
  }
  for (int a = 0; a < m.nu; ++a) {
    const int id = m.actuator_trnid[2 * a];
    switch (m.actuator_trntype[a]) {
      case mjTRN_JOINT:
      case mjTRN_JOINTINPARENT:
        bodies.push_back(m.jnt_bodyid[id]);
        break;
      case mjTRN_TENDON:
        for (int w = m.tendon_adr[id]; w < m.tendon_adr[id] + m.tendon_num[id]; ++w) {
          if (m.wrap_type[w] == mjWRAP_JOINT) bodies.push_back(m.jnt_bodyid[m.wrap_objid[w]]);
          if (m.wrap_type[w] == mjWRAP_SITE) bodies.push_back(m.site_bodyid[m.wrap_objid[w]]);
        }
        break;
      case mjTRN_SLIDERCRANK:
      case mjTRN_SITE:
        bodies.push_back(m.site_bodyid[id]);
        break;
      case mjTRN_BODY:
        bodies.push_back(id);
        break;
      default:
        break;
    }
  }
  return bodies;
}

std::string BodyName(const mjModel& m, int b) {
  const char* n = mj_id2name(&m, mjOBJ_BODY, b);
  return n != nullptr && *n != '\0' ? fmt::format("\"{}\"", n) : fmt::format("body {}", b);
}

bool HasPlane(const mjModel& m) {
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_type[g] == mjGEOM_PLANE) return true;
  }
  return false;
}

// how far the robot (the subtree of `root`) must rise so that no geom's bounding sphere reaches
// below z = 0
double LiftToFloor(const mjModel& m, int root) {
  const DataPtr d = MakeData(m);
  if (!d) throw InputError("MuJoCo could not allocate simulation data");
  mjData* data = d.get();
  auto forward = [&m, data] { mj_forward(&m, data); };
  if (!GuardMujoco(forward)) throw InputError("MuJoCo cannot compute the model's pose: " + LastMujocoError());
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.body_rootid[m.geom_bodyid[g]] != root || m.geom_type[g] == mjGEOM_PLANE) continue;
    lowest = std::min(lowest, d->geom_xpos[3 * g + 2] - m.geom_rbound[g]);
  }
  return std::isfinite(lowest) ? std::max(0.0, -lowest) + 0.01 : 0.0;
}

// An added position servo reaches its force limit at this error (rad, or m for a slide).
constexpr double kServoError = 0.25;

struct ServoGains {
  double kp = 0.0;  // N·m/rad (N/m)
  double kv = 0.0;  // N·m·s/rad (N·s/m)
};

// the gains of a servo of force limit `force` on joint j: full force at kServoError, but no
// stiffer than the timestep integrates stably for the joint's own inertia (at qpos0, armature
// included: omega h <= 0.5), and critically damped for that inertia
ServoGains ServoGainsFor(const mjModel& m, int j, double force, double timestep) {
  const double inertia = m.dof_M0[m.jnt_dofadr[j]];
  const double stable = inertia * (0.5 / timestep) * (0.5 / timestep);
  const double kp = inertia > 0.0 ? std::min(force / kServoError, stable) : force / kServoError;
  return {kp, 2.0 * std::sqrt(kp * std::max(inertia, 0.0))};
}

// the bytes of a file, or nullopt when it cannot be read
std::optional<std::string> ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string SaveLastXml(const std::string& shown_path) {
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / fmt::format("sigel-model-{}.xml", ::getpid());
  std::array<char, 1024> error{};
  const int ok = mj_saveLastXML(tmp.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  const std::string text = ReadBytes(tmp).value_or("");
  std::filesystem::remove(tmp);
  if (ok == 0 || text.empty()) {
    throw InputError(fmt::format("{}: MuJoCo cannot convert the model: {}", shown_path, error.data()));
  }
  return text;
}

tinyxml2::XMLElement* FirstOrNewChild(tinyxml2::XMLElement* parent, const char* name) {
  tinyxml2::XMLElement* e = parent->FirstChildElement(name);
  return e != nullptr ? e : parent->InsertNewChildElement(name);
}

// files handed to MuJoCo from memory. MuJoCo's VFS keeps a file's name without its folder and
// looks a file up by that name before it tries the disk.
class VirtualFiles {
 public:
  VirtualFiles() : vfs_(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs_.get()); }
  VirtualFiles(const VirtualFiles&) = delete;
  VirtualFiles& operator=(const VirtualFiles&) = delete;
  ~VirtualFiles() { mj_deleteVFS(vfs_.get()); }

  // `shown_path` names the model in errors
  void Add(const std::string& name, const std::string& bytes, const std::string& shown_path) {
    if (mj_makeEmptyFileVFS(vfs_.get(), name.c_str(), static_cast<int>(bytes.size())) != 0) {
      throw InputError(fmt::format("{}: cannot hand \"{}\" to MuJoCo in memory", shown_path, name));
    }
    const int file = mj_findFileVFS(vfs_.get(), name.c_str());
    std::copy(bytes.begin(), bytes.end(), static_cast<char*>(vfs_->filedata[file]));
  }
  const mjVFS* vfs() const { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_;  // large: never on the stack
};

// a prepared model's in-memory name, as if it stood beside `original`, so that the model's
// relative asset paths resolve from its folder
std::string StagedName(const std::string& original, const std::string& suffix) {
  const std::filesystem::path source(original);
  return (source.parent_path() / (source.stem().string() + suffix)).string();
}

std::string PrintXml(const tinyxml2::XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

// a URDF robot is fixed to the world unless a floating joint frees its root link: add one.
// Returns whether it did (a URDF with several root links is left to MuJoCo to reject).
bool FreeUrdfBase(tinyxml2::XMLDocument& doc, tinyxml2::XMLElement* robot) {
  std::set<std::string> children;
  for (auto* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    const char* type = j->Attribute("type");
    if (type != nullptr && std::string(type) == "floating") return false;
    if (auto* child = j->FirstChildElement("child"); child != nullptr && child->Attribute("link") != nullptr) {
      children.insert(child->Attribute("link"));
    }
  }
  std::vector<std::string> roots;
  for (auto* l = robot->FirstChildElement("link"); l != nullptr; l = l->NextSiblingElement("link")) {
    if (const char* name = l->Attribute("name"); name != nullptr && children.count(name) == 0) roots.emplace_back(name);
  }
  if (roots.size() != 1) return false;
  tinyxml2::XMLElement* world = doc.NewElement("link");
  world->SetAttribute("name", "sigel_world");
  robot->InsertFirstChild(world);
  tinyxml2::XMLElement* joint = doc.NewElement("joint");
  joint->SetAttribute("name", "sigel_base");
  joint->SetAttribute("type", "floating");
  joint->InsertNewChildElement("parent")->SetAttribute("link", "sigel_world");
  joint->InsertNewChildElement("child")->SetAttribute("link", roots.front().c_str());
  robot->InsertAfterChild(world, joint);
  return true;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool IsFile(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

// Finds the files that a URDF's mesh paths mean. MuJoCo 2.2.2 keeps only a mesh path's file name
// and looks beside the URDF; URDFs write paths relative to themselves, `package://NAME/...` (ROS)
// or paths that no longer match the folders they ship in.
class MeshFinder {
 public:
  explicit MeshFinder(const std::string& urdf)
      : urdf_(urdf), dir_(std::filesystem::absolute(urdf).lexically_normal().parent_path()) {}

  // the file, or InputError naming the path and where sigel looked
  std::filesystem::path Find(const std::string& written) {
    std::string path = written;
    if (path.rfind("file://", 0) == 0) path = path.substr(7);
    std::vector<std::string> looked;
    std::filesystem::path rest;
    if (path.rfind("package://", 0) == 0) {
      // NAME is a folder above the URDF, or a folder beside one of those (a ROS workspace)
      const std::string spec = path.substr(10);
      const std::size_t slash = spec.find('/');
      const std::string package = spec.substr(0, slash);
      rest = slash == std::string::npos ? "" : spec.substr(slash + 1);
      for (std::filesystem::path d = dir_;; d = d.parent_path()) {
        if (d.filename() == package && IsFile(d / rest)) return d / rest;
        if (IsFile(d / package / rest)) return d / package / rest;
        if (d == d.parent_path() || d.empty()) break;
      }
      looked.push_back(fmt::format("a package folder \"{}\" at or above {}", package, dir_.string()));
    } else {
      rest = path;
      const std::filesystem::path as_written = rest.is_absolute() ? rest : dir_ / rest;
      if (IsFile(as_written)) return as_written;
      looked.push_back(as_written.lexically_normal().string());
    }
    const std::string name = rest.filename().string();
    if (!name.empty()) {
      for (const std::filesystem::path& f : Tree()) {
        if (Lower(f.filename().string()) == Lower(name)) return f;
      }
    }
    looked.push_back(fmt::format("a file named \"{}\" in {} and its sub-folders", name, dir_.string()));
    throw InputError(
        fmt::format("{}: mesh \"{}\" not found; looked for {}", urdf_, written, fmt::join(looked, ", then ")));
  }

 private:
  static constexpr int kMaxDepth = 4;

  // the files in the URDF's folder and its sub-folders (hidden ones skipped), nearest first,
  // each level in name order
  const std::vector<std::filesystem::path>& Tree() {
    if (tree_) return *tree_;
    tree_.emplace();
    std::vector<std::filesystem::path> level{dir_};
    for (int depth = 0; depth <= kMaxDepth && !level.empty(); ++depth) {
      std::vector<std::filesystem::path> next;
      for (const std::filesystem::path& d : level) {
        std::vector<std::filesystem::path> files;
        std::error_code ec;
        for (const auto& entry : std::filesystem::directory_iterator(d, ec)) {
          const std::string n = entry.path().filename().string();
          if (n.empty() || n[0] == '.') continue;
          std::error_code type_ec;
          if (entry.is_directory(type_ec)) {
            next.push_back(entry.path());
          } else if (entry.is_regular_file(type_ec)) {
            files.push_back(entry.path());
          }
        }
        std::sort(files.begin(), files.end());
        tree_->insert(tree_->end(), files.begin(), files.end());
      }
      std::sort(next.begin(), next.end());
      level = std::move(next);
    }
    return *tree_;
  }

  std::string urdf_;
  std::filesystem::path dir_;
  std::optional<std::vector<std::filesystem::path>> tree_;
};

// a URDF made loadable: its edited text and the mesh files it now names
struct UrdfEdit {
  std::string text;
  std::vector<std::pair<std::string, std::filesystem::path>> meshes;  // in-memory name, file
  bool freed = false;                                                 // a floating base was added
};

// frees a fixed root link and points every mesh at a found file, under a name of its own (two
// files of one name in different folders stay apart). nullopt: not readable as a URDF here,
// left to MuJoCo to report.
std::optional<UrdfEdit> EditUrdf(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) return std::nullopt;
  tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return std::nullopt;
  // MuJoCo 2.2.2's URDF reader crashes on a joint type it does not know: refuse it here
  for (auto* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    static constexpr std::array<std::string_view, 6> kTypes = {"revolute", "continuous", "prismatic",
                                                               "fixed",    "floating",   "planar"};
    const char* type = j->Attribute("type");
    if (type == nullptr || std::find(kTypes.begin(), kTypes.end(), type) == kTypes.end()) {
      const char* name = j->Attribute("name");
      throw InputError(fmt::format("{}:{}: joint \"{}\": type \"{}\" is not a URDF joint type ({})", path,
                                   j->GetLineNum(), name != nullptr ? name : "", type != nullptr ? type : "",
                                   fmt::join(kTypes, ", ")));
    }
  }
  UrdfEdit edit;
  edit.freed = FreeUrdfBase(doc, robot);
  MeshFinder finder(path);
  std::map<std::filesystem::path, std::string> name_of;
  std::set<std::string> taken;  // lower case: MuJoCo may compare names so
  for (auto* link = robot->FirstChildElement("link"); link != nullptr; link = link->NextSiblingElement("link")) {
    for (auto* shape = link->FirstChildElement(); shape != nullptr; shape = shape->NextSiblingElement()) {
      auto* geometry = shape->FirstChildElement("geometry");
      auto* mesh = geometry != nullptr ? geometry->FirstChildElement("mesh") : nullptr;
      const char* written = mesh != nullptr ? mesh->Attribute("filename") : nullptr;
      if (written == nullptr) continue;
      const std::filesystem::path file = finder.Find(written).lexically_normal();
      auto known = name_of.find(file);
      if (known == name_of.end()) {
        std::string name = file.filename().string();
        for (int k = 2; taken.count(Lower(name)) > 0; ++k) {
          name = fmt::format("{}_{}{}", file.stem().string(), k, file.extension().string());
        }
        taken.insert(Lower(name));
        known = name_of.emplace(file, name).first;
        edit.meshes.emplace_back(name, file);
      }
      mesh->SetAttribute("filename", known->second.c_str());
    }
  }
  edit.text = PrintXml(doc);
  return edit;
}

bool IsUrdf(const std::string& path) {
  if (std::filesystem::path(path).extension() == ".urdf") return true;
  tinyxml2::XMLDocument doc;
  return doc.LoadFile(path.c_str()) == tinyxml2::XML_SUCCESS && doc.FirstChildElement("robot") != nullptr;
}

}  // namespace

bool IsHingeOrSlide(const mjModel& m, int joint) {
  return m.jnt_type[joint] == mjJNT_HINGE || m.jnt_type[joint] == mjJNT_SLIDE;
}

int RobotRoot(const mjModel& m, const std::string& torso, const std::string& path) {
  if (!torso.empty()) {
    const int b = mj_name2id(&m, mjOBJ_BODY, torso.c_str());
    if (b <= 0) throw InputError(fmt::format("{}: robot.torso = \"{}\": no such body", path, torso));
    return m.body_rootid[b];
  }
  std::set<int> roots;
  for (int b : DrivenBodies(m)) {
    if (b > 0) roots.insert(m.body_rootid[b]);
  }
  if (roots.empty()) throw InputError(fmt::format("{}: no movable body: no actuator moves any body", path));
  if (roots.size() > 1) {
    std::vector<std::string> names;
    for (int r : roots) names.push_back(BodyName(m, r));
    throw InputError(
        fmt::format("{}: {} root bodies carry actuated joints ({}); set robot.torso to a body of the robot to measure",
                    path, roots.size(), fmt::join(names, ", ")));
  }
  return *roots.begin();
}

PreparedModel PrepareModel(const std::string& path, const RobotDef& def, double timestep) {
  sim::InstallMujocoHandlers();
  // mj_saveLastXML reads MuJoCo's global copy of the last parsed file
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);

  PreparedModel out;
  VirtualFiles files;
  ModelPtr m0;
  const bool rrb = IsRrbPath(path);
  // what MuJoCo would open or silently replace, before it reads anything (a SIGEL robot is
  // read by sigel itself)
  if (!rrb) CheckModelSource(path);
  std::optional<UrdfEdit> urdf = !rrb && IsUrdf(path) ? EditUrdf(path) : std::nullopt;
  if (rrb) {
    // SIGEL 1.3's robot, assembled as MJCF with its meshes inline
    RrbMjcf converted = sigel13::ReadRrbAsMjcf(path);
    out.not_reproduced = std::move(converted.not_reproduced);
    const std::string staged = StagedName(path, ".sigel.rrb.xml");  // not the name of the later stage
    files.Add(staged, converted.xml, path);
    m0 = LoadXml(staged, path, files.vfs());
  } else if (urdf) {
    for (const auto& [name, file] : urdf->meshes) {
      try {
        CheckInputFile(file.string(), "mesh");
      } catch (const InputError& error) {
        throw InputError(fmt::format("{}: {}", path, error.what()));
      }
      const std::optional<std::string> bytes = ReadBytes(file);
      if (!bytes) throw InputError(fmt::format("{}: cannot read mesh file {}", path, file.string()));
      files.Add(name, *bytes, path);
    }
    const std::string staged = StagedName(path, ".sigel.urdf");
    files.Add(staged, urdf->text, path);
    m0 = LoadXml(staged, path, files.vfs());
    out.added_free_base = urdf->freed;
  } else {
    m0 = LoadXml(path, path, nullptr);
  }
  CheckModelNumbers(*m0, path);
  if (m0->nbody < 2) throw InputError(fmt::format("{}: the model has no movable body", path));
  out.added_floor = !HasPlane(*m0);
  out.added_actuators = m0->nu == 0;
  bool any_joint = false;
  for (int j = 0; j < m0->njnt; ++j) any_joint = any_joint || IsHingeOrSlide(*m0, j);
  if (out.added_actuators && !any_joint) {
    throw InputError(fmt::format("{}: the model has no hinge or slide joints for sigel to drive", path));
  }
  out.root = RobotRoot(*m0, def.torso, path);
  // the robot's hinge and slide joints, which get the added actuators
  std::vector<int> joints;
  for (int j = 0; j < m0->njnt && out.added_actuators; ++j) {
    if (!IsHingeOrSlide(*m0, j) || m0->body_rootid[m0->jnt_bodyid[j]] != out.root) continue;
    const char* name = mj_id2name(m0.get(), mjOBJ_JOINT, j);
    if (name == nullptr || *name == '\0') {
      throw InputError(fmt::format("{}: joint {} has no name, so sigel cannot attach an actuator to it", path, j));
    }
    joints.push_back(j);
  }
  // only a root without any degree of freedom is welded to the world: free it
  const bool free_in_mjcf = m0->body_jntnum[out.root] == 0;
  out.added_free_base = out.added_free_base || free_in_mjcf;
  if (!free_in_mjcf && !out.added_floor && !out.added_actuators) {
    out.model = std::move(m0);
    return out;
  }

  double total_mass = 0.0;  // the robot's
  for (int b = 1; b < m0->nbody; ++b) total_mass += m0->body_rootid[b] == out.root ? m0->body_mass[b] : 0.0;
  const double torque = def.motor_torque > 0.0 ? def.motor_torque : 0.5 * total_mass * 9.81 * m0->stat.extent;
  const double lift = free_in_mjcf ? LiftToFloor(*m0, out.root) : 0.0;
  // the root's place among the world's children, which the saved file lists in body order
  int root_index = 0;
  for (int b = 1; b < out.root; ++b) root_index += m0->body_parentid[b] == 0 ? 1 : 0;
  const std::string text = SaveLastXml(path);

  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(fmt::format("{}: cannot read MuJoCo's conversion of the model: {}", path, doc.ErrorStr()));
  }
  tinyxml2::XMLElement* root = doc.FirstChildElement("mujoco");
  tinyxml2::XMLElement* world = root != nullptr ? root->FirstChildElement("worldbody") : nullptr;
  if (world == nullptr) throw InputError(fmt::format("{}: the converted model has no worldbody", path));

  if (free_in_mjcf) {
    tinyxml2::XMLElement* base = world->FirstChildElement("body");
    for (int i = 0; i < root_index && base != nullptr; ++i) base = base->NextSiblingElement("body");
    if (base == nullptr) throw InputError(fmt::format("{}: the converted model lacks the robot's root body", path));
    tinyxml2::XMLElement* free = doc.NewElement("freejoint");
    free->SetAttribute("name", "sigel_base");
    base->InsertFirstChild(free);
    std::array<double, 3> pos{0.0, 0.0, 0.0};
    if (const char* p = base->Attribute("pos")) std::sscanf(p, "%lf %lf %lf", &pos[0], &pos[1], &pos[2]);
    base->SetAttribute("pos", fmt::format("{} {} {}", pos[0], pos[1], pos[2] + lift).c_str());
  }
  if (out.added_floor) {
    tinyxml2::XMLElement* floor = doc.NewElement("geom");
    floor->SetAttribute("name", "sigel_floor");
    floor->SetAttribute("type", "plane");
    floor->SetAttribute("size", "50 50 0.1");
    world->InsertFirstChild(floor);
  }
  if (out.added_actuators) {
    tinyxml2::XMLElement* actuators = FirstOrNewChild(root, "actuator");
    for (int j : joints) {
      const std::string joint = mj_id2name(m0.get(), mjOBJ_JOINT, j);
      if (def.add_actuators == AddedActuators::kTorque) {
        tinyxml2::XMLElement* motor = actuators->InsertNewChildElement("motor");
        motor->SetAttribute("name", ("sigel_motor_" + joint).c_str());
        motor->SetAttribute("joint", joint.c_str());
        motor->SetAttribute("gear", fmt::format("{}", torque).c_str());
        motor->SetAttribute("ctrllimited", "true");
        motor->SetAttribute("ctrlrange", "-1 1");
        continue;
      }
      // a PD servo: force = kp (ctrl - q) - kv qdot, within +-torque; ctrl spans the joint's range
      const ServoGains g = ServoGainsFor(*m0, j, torque, timestep);
      const bool limited = m0->jnt_limited[j] && m0->jnt_range[2 * j] < m0->jnt_range[2 * j + 1];
      const double reach = m0->jnt_type[j] == mjJNT_HINGE ? std::numbers::pi : m0->stat.extent;
      tinyxml2::XMLElement* servo = actuators->InsertNewChildElement("general");
      servo->SetAttribute("name", ("sigel_servo_" + joint).c_str());
      servo->SetAttribute("joint", joint.c_str());
      servo->SetAttribute("ctrllimited", "true");
      servo->SetAttribute("ctrlrange",
                          limited ? fmt::format("{} {}", m0->jnt_range[2 * j], m0->jnt_range[2 * j + 1]).c_str()
                                  : fmt::format("{} {}", -reach, reach).c_str());
      servo->SetAttribute("forcelimited", "true");
      servo->SetAttribute("forcerange", fmt::format("{} {}", -torque, torque).c_str());
      servo->SetAttribute("gainprm", fmt::format("{}", g.kp).c_str());
      servo->SetAttribute("biastype", "affine");
      servo->SetAttribute("biasprm", fmt::format("0 {} {}", -g.kp, -g.kv).c_str());
    }
  }
  const std::string staged = StagedName(path, ".sigel.xml");
  files.Add(staged, PrintXml(doc), path);
  ModelPtr prepared_model = LoadXml(staged, path, files.vfs());
  CheckModelNumbers(*prepared_model, path);  // and what sigel added
  out.root = RobotRoot(*prepared_model, def.torso, path);
  out.model = std::move(prepared_model);
  return out;
}

}  // namespace sigel::model
