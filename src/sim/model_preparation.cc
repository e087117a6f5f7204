#include "src/sim/model_preparation.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/sim/mujoco_errors.h"

namespace sigel::sim {

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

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
// model without actuators, those of every hinge and slide joint, which get motors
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
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(&m), mj_deleteData);
  mj_forward(&m, d.get());
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.body_rootid[m.geom_bodyid[g]] != root || m.geom_type[g] == mjGEOM_PLANE) continue;
    lowest = std::min(lowest, d->geom_xpos[3 * g + 2] - m.geom_rbound[g]);
  }
  return std::isfinite(lowest) ? std::max(0.0, -lowest) + 0.01 : 0.0;
}

std::string SaveLastXml(const std::string& shown_path) {
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / fmt::format("sigel-model-{}.xml", ::getpid());
  std::array<char, 1024> error{};
  const int ok = mj_saveLastXML(tmp.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  std::ifstream in(tmp);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(tmp);
  if (ok == 0 || text.str().empty()) {
    throw InputError(fmt::format("{}: MuJoCo cannot convert the model: {}", shown_path, error.data()));
  }
  return text.str();
}

tinyxml2::XMLElement* FirstOrNewChild(tinyxml2::XMLElement* parent, const char* name) {
  tinyxml2::XMLElement* e = parent->FirstChildElement(name);
  return e != nullptr ? e : parent->InsertNewChildElement(name);
}

// an in-memory file named as if it stood beside `original`, so relative asset paths resolve
class StagedFile {
 public:
  StagedFile(const std::string& original, const std::string& suffix, const std::string& text)
      : vfs_(std::make_unique<mjVFS>()) {
    mj_defaultVFS(vfs_.get());
    const std::filesystem::path source(original);
    name_ = (source.parent_path() / (source.stem().string() + suffix)).string();
    if (mj_makeEmptyFileVFS(vfs_.get(), name_.c_str(), static_cast<int>(text.size())) != 0) {
      throw InputError(fmt::format("{}: cannot stage the prepared model", original));
    }
    const int file = mj_findFileVFS(vfs_.get(), name_.c_str());
    std::copy(text.begin(), text.end(), static_cast<char*>(vfs_->filedata[file]));
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile() { mj_deleteVFS(vfs_.get()); }

  const std::string& name() const { return name_; }
  const mjVFS* vfs() const { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_;  // large: never on the stack
  std::string name_;
};

std::string PrintXml(const tinyxml2::XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

// a URDF robot is fixed to the world unless a floating joint frees its root link: add one.
// Returns the edited text, or "" when the file needs no change (or is left to MuJoCo to reject).
std::string FreeUrdfBase(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) return "";
  tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return "";
  std::set<std::string> children;
  for (auto* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    const char* type = j->Attribute("type");
    if (type != nullptr && std::string(type) == "floating") return "";
    if (auto* child = j->FirstChildElement("child"); child != nullptr && child->Attribute("link") != nullptr) {
      children.insert(child->Attribute("link"));
    }
  }
  std::vector<std::string> roots;
  for (auto* l = robot->FirstChildElement("link"); l != nullptr; l = l->NextSiblingElement("link")) {
    if (const char* name = l->Attribute("name"); name != nullptr && children.count(name) == 0) roots.emplace_back(name);
  }
  if (roots.size() != 1) return "";
  tinyxml2::XMLElement* world = doc.NewElement("link");
  world->SetAttribute("name", "sigel_world");
  robot->InsertFirstChild(world);
  tinyxml2::XMLElement* joint = doc.NewElement("joint");
  joint->SetAttribute("name", "sigel_base");
  joint->SetAttribute("type", "floating");
  joint->InsertNewChildElement("parent")->SetAttribute("link", "sigel_world");
  joint->InsertNewChildElement("child")->SetAttribute("link", roots.front().c_str());
  robot->InsertAfterChild(world, joint);
  return PrintXml(doc);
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

PreparedModel PrepareModel(const std::string& path, const RobotDef& def) {
  InstallMujocoHandlers();
  // mj_saveLastXML reads MuJoCo's global copy of the last parsed file
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);

  PreparedModel out;
  std::unique_ptr<StagedFile> urdf;
  if (IsUrdf(path)) {
    const std::string freed = FreeUrdfBase(path);
    if (!freed.empty()) {
      urdf = std::make_unique<StagedFile>(path, ".sigel.urdf", freed);
      out.added_free_base = true;
    }
  }
  ModelPtr m0 = urdf ? LoadXml(urdf->name(), path, urdf->vfs()) : LoadXml(path, path, nullptr);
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
  std::vector<std::string> joints;
  for (int j = 0; j < m0->njnt && out.added_actuators; ++j) {
    if (!IsHingeOrSlide(*m0, j) || m0->body_rootid[m0->jnt_bodyid[j]] != out.root) continue;
    const char* name = mj_id2name(m0.get(), mjOBJ_JOINT, j);
    if (name == nullptr || *name == '\0') {
      throw InputError(fmt::format("{}: joint {} has no name, so sigel cannot attach a motor to it", path, j));
    }
    joints.emplace_back(name);
  }
  // only a root without any degree of freedom is welded to the world: free it
  const bool free_in_mjcf = m0->body_jntnum[out.root] == 0;
  out.added_free_base = out.added_free_base || free_in_mjcf;
  if (!free_in_mjcf && !out.added_floor && !out.added_actuators) {
    out.model = m0.release();
    return out;
  }

  double total_mass = 0.0;
  for (int b = 0; b < m0->nbody; ++b) total_mass += m0->body_mass[b];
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
    for (const std::string& joint : joints) {
      tinyxml2::XMLElement* motor = actuators->InsertNewChildElement("motor");
      motor->SetAttribute("name", ("sigel_motor_" + joint).c_str());
      motor->SetAttribute("joint", joint.c_str());
      motor->SetAttribute("gear", fmt::format("{}", torque).c_str());
      motor->SetAttribute("ctrllimited", "true");
      motor->SetAttribute("ctrlrange", "-1 1");
    }
  }
  const StagedFile prepared(path, ".sigel.xml", PrintXml(doc));
  ModelPtr prepared_model = LoadXml(prepared.name(), path, prepared.vfs());
  out.root = RobotRoot(*prepared_model, def.torso, path);
  out.model = prepared_model.release();
  return out;
}

}  // namespace sigel::sim
