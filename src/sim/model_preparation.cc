#include "src/sim/model_preparation.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <unistd.h>
#include <algorithm>
#include <array>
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

bool HasFreeRoot(const mjModel& m) {
  for (int b = 1; b < m.nbody; ++b) {
    if (m.body_parentid[b] == 0 && m.body_jntnum[b] > 0 && m.jnt_type[m.body_jntadr[b]] == mjJNT_FREE) return true;
  }
  return false;
}

bool HasPlane(const mjModel& m) {
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_type[g] == mjGEOM_PLANE) return true;
  }
  return false;
}

// how far the robot must rise so that no geom's bounding sphere reaches below z = 0
double LiftToFloor(const mjModel& m) {
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(&m), mj_deleteData);
  mj_forward(&m, d.get());
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_bodyid[g] == 0 || m.geom_type[g] == mjGEOM_PLANE) continue;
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

PreparedModel PrepareModel(const std::string& path, double motor_torque) {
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
  const bool free_in_mjcf = !HasFreeRoot(*m0);
  out.added_free_base = out.added_free_base || free_in_mjcf;
  out.added_floor = !HasPlane(*m0);
  out.added_motors = m0->nu == 0;
  if (!out.added_free_base && !out.added_floor && !out.added_motors) {
    out.model = m0.release();
    return out;
  }

  std::vector<std::string> joints;
  for (int j = 0; j < m0->njnt; ++j) {
    if (m0->jnt_type[j] != mjJNT_HINGE && m0->jnt_type[j] != mjJNT_SLIDE) continue;
    const char* name = mj_id2name(m0.get(), mjOBJ_JOINT, j);
    if (name == nullptr || *name == '\0') {
      throw InputError(fmt::format("{}: joint {} has no name, so sigel cannot attach a motor to it", path, j));
    }
    joints.emplace_back(name);
  }
  if (out.added_motors && joints.empty()) {
    throw InputError(fmt::format("{}: the model has no hinge or slide joints for sigel to drive", path));
  }
  double total_mass = 0.0;
  for (int b = 0; b < m0->nbody; ++b) total_mass += m0->body_mass[b];
  const double torque = motor_torque > 0.0 ? motor_torque : 0.5 * total_mass * 9.81 * m0->stat.extent;
  const double lift = out.added_free_base ? LiftToFloor(*m0) : 0.0;
  const std::string text = SaveLastXml(path);

  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(fmt::format("{}: cannot read MuJoCo's conversion of the model: {}", path, doc.ErrorStr()));
  }
  tinyxml2::XMLElement* root = doc.FirstChildElement("mujoco");
  tinyxml2::XMLElement* world = root != nullptr ? root->FirstChildElement("worldbody") : nullptr;
  if (world == nullptr) throw InputError(fmt::format("{}: the converted model has no worldbody", path));

  if (out.added_free_base) {
    std::vector<tinyxml2::XMLElement*> bodies;
    for (auto* b = world->FirstChildElement("body"); b != nullptr; b = b->NextSiblingElement("body"))
      bodies.push_back(b);
    if (bodies.size() != 1) {
      throw InputError(
          fmt::format("{}: the model is fixed to the world and has {} root bodies; sigel can free exactly one", path,
                      bodies.size()));
    }
    tinyxml2::XMLElement* base = bodies.front();
    if (free_in_mjcf && base->FirstChildElement("joint") != nullptr) {
      // the root body turns on its own joints: carry it on a new free body of negligible mass
      tinyxml2::XMLElement* carrier = doc.NewElement("body");
      carrier->SetAttribute("name", "sigel_base");
      world->InsertAfterChild(base, carrier);
      tinyxml2::XMLElement* inertial = carrier->InsertNewChildElement("inertial");
      inertial->SetAttribute("pos", "0 0 0");
      inertial->SetAttribute("mass", "0.001");
      inertial->SetAttribute("diaginertia", "1e-6 1e-6 1e-6");
      carrier->InsertEndChild(base);
      base = carrier;
    }
    if (free_in_mjcf) {
      tinyxml2::XMLElement* free = doc.NewElement("freejoint");
      free->SetAttribute("name", "sigel_base");
      base->InsertFirstChild(free);
    }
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
  if (out.added_motors) {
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
  out.model = prepared_model.release();
  return out;
}

}  // namespace sigel::sim
