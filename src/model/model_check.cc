#include "src/model/model_check.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"

namespace sigel::model {

namespace fs = std::filesystem;

namespace {

// --- the model's files ----------------------------------------------------------------------

// attributes that hold names or paths, never numbers (a body may be named "inf")
bool HoldsText(std::string_view tag, std::string_view attribute) {
  static const std::set<std::string_view> kText = {
      "name",     "class",    "childclass", "model",      "prefix",   "content_type", "meshdir",  "texturedir",
      "assetdir", "joint",    "joint1",     "joint2",     "jointinparent", "body",    "body1",    "body2",
      "site",     "site1",    "site2",      "geom",       "geom1",    "geom2",        "tendon",   "tendon1",
      "tendon2",  "mesh",     "material",   "texture",    "hfield",   "skin",         "target",   "objname",
      "refname",  "slidersite", "cranksite", "actuator",  "sidesite", "camera",       "link",     "type"};
  return kText.count(attribute) > 0 || attribute.starts_with("file") || (tag == "text" && attribute == "data");
}

// the attribute's value when it is a list of numbers of which one is nan or inf
bool NonFiniteNumbers(const char* value) {
  std::istringstream tokens(value);
  bool non_finite = false;
  int count = 0;
  for (std::string token; tokens >> token; ++count) {
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) return false;  // not a number: not ours to judge
    non_finite = non_finite || !std::isfinite(x);
  }
  return count > 0 && non_finite;
}

// `geom "foot"`, or an unnamed element by its nearest named ancestor: `inertial in link "leg"`
std::string Describe(const tinyxml2::XMLElement& e) {
  if (const char* name = e.Attribute("name")) return fmt::format("{} \"{}\"", e.Name(), name);
  for (const tinyxml2::XMLNode* up = e.Parent(); up != nullptr; up = up->Parent()) {
    const tinyxml2::XMLElement* a = up->ToElement();
    if (a != nullptr && a->Attribute("name") != nullptr) {
      return fmt::format("{} in {} \"{}\"", e.Name(), a->Name(), a->Attribute("name"));
    }
  }
  return e.Name();
}

// what MuJoCo does with a nan where a user meant a number
std::string_view WhatMujocoDoes(std::string_view tag, std::string_view attribute) {
  if (attribute == "mass" && (tag == "geom" || tag == "mass")) {
    return " (MuJoCo 2.2.2 would silently give the geom a mass from its density instead)";
  }
  if (attribute == "pos" || attribute == "quat" || attribute == "euler" || attribute == "axisangle") {
    return " (MuJoCo 2.2.2 would silently take it as unset)";
  }
  return "";
}

// one parsed XML file of the model
struct SourceFile {
  std::string shown;  // as the error names it: "" for the model itself, else its path
  std::unique_ptr<tinyxml2::XMLDocument> doc;
};

class SourceCheck {
 public:
  explicit SourceCheck(const std::string& model)
      : model_(model), dir_(fs::absolute(model).lexically_normal().parent_path()) {}

  void Run() {
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    if (doc->LoadFile(model_.c_str()) != tinyxml2::XML_SUCCESS) return;
    const tinyxml2::XMLElement* root = doc->RootElement();
    mjcf_ = root != nullptr && std::string_view(root->Name()) == "mujoco";
    files_.push_back({"", std::move(doc)});
    // includes are read as they are found: the list grows while it is walked. A document without
    // a root element (only a declaration or comments: found by the fuzzer) has nothing to check;
    // MuJoCo's parser gives the error.
    for (const Pass pass : {Pass::kIncludes, Pass::kCheck}) {
      for (std::size_t f = 0; f < files_.size(); ++f) {
        if (const tinyxml2::XMLElement* top = files_[f].doc->RootElement()) Walk(*top, f, pass);
      }
    }
  }

 private:
  enum class Pass { kIncludes, kCheck };
  static constexpr std::size_t kMaxFiles = 1000;

  void Walk(const tinyxml2::XMLElement& e, std::size_t file, Pass pass) {
    if (pass == Pass::kIncludes) {
      if (mjcf_ && std::string_view(e.Name()) == "include" && e.Attribute("file") != nullptr) Include(e, file);
      if (mjcf_ && std::string_view(e.Name()) == "compiler") Folders(e);
    } else {
      Numbers(e, file);
      if (mjcf_ && std::string_view(e.Name()) != "include") Assets(e, file);
    }
    for (const tinyxml2::XMLElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      Walk(*c, file, pass);
    }
  }

  // MuJoCo 2.2.2 reads every include, however deep, relative to the model's own folder
  void Include(const tinyxml2::XMLElement& e, std::size_t file) {
    const fs::path written = e.Attribute("file");
    const fs::path path = written.is_absolute() ? written : dir_ / written;
    std::error_code error;
    if (!fs::exists(fs::symlink_status(path, error)) || files_.size() >= kMaxFiles) return;  // MuJoCo says so
    CheckFile(path, "included model", e, file);
    const std::string key = fs::weakly_canonical(path, error).string();
    if (!included_.insert(key).second) return;  // MuJoCo refuses a file included twice
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    if (doc->LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS || doc->RootElement() == nullptr) return;
    files_.push_back({written.string(), std::move(doc)});
  }

  void Folders(const tinyxml2::XMLElement& e) {
    for (const char* a : {"meshdir", "texturedir", "assetdir"}) {
      if (const char* d = e.Attribute(a)) folders_.insert(d);
    }
  }

  // a mesh's, texture's, height field's or skin's files, wherever the compiler's folders put them
  void Assets(const tinyxml2::XMLElement& e, std::size_t file) {
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a != nullptr; a = a->Next()) {
      if (!std::string_view(a->Name()).starts_with("file")) continue;
      const fs::path written = a->Value();
      std::vector<fs::path> candidates;
      if (written.is_absolute()) candidates.push_back(written);
      for (const std::string& folder : folders_) {
        const fs::path base = fs::path(folder).is_absolute() ? fs::path(folder) : dir_ / folder;
        if (!written.is_absolute()) candidates.push_back(base / written);
      }
      for (const fs::path& c : candidates) {
        std::error_code error;
        if (fs::exists(fs::symlink_status(c, error))) CheckFile(c, e.Name(), e, file);
      }
    }
  }

  void Numbers(const tinyxml2::XMLElement& e, std::size_t file) {
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a != nullptr; a = a->Next()) {
      if (HoldsText(e.Name(), a->Name()) || !NonFiniteNumbers(a->Value())) continue;
      const bool one = std::string_view(a->Value()).find_first_of(" \t\n") == std::string_view::npos;
      throw InputError(fmt::format("{}: {}: {} is {}, not a finite number{}", Where(e, file), Describe(e), a->Name(),
                                   one ? a->Value() : fmt::format("\"{}\"", a->Value()),
                                   WhatMujocoDoes(e.Name(), a->Name())));
    }
  }

  void CheckFile(const fs::path& path, const std::string& what, const tinyxml2::XMLElement& e, std::size_t file) {
    try {
      CheckInputFile(path.string(), what);
    } catch (const InputError& error) {
      throw InputError(fmt::format("{}: {}", Where(e, file), error.what()));
    }
  }

  // "robot.xml:7", or for an included file "robot.xml: parts/leg.xml:3"
  std::string Where(const tinyxml2::XMLElement& e, std::size_t file) const {
    const std::string& shown = files_[file].shown;
    return shown.empty() ? fmt::format("{}:{}", model_, e.GetLineNum())
                         : fmt::format("{}: {}:{}", model_, shown, e.GetLineNum());
  }

  std::string model_;
  fs::path dir_;
  bool mjcf_ = false;
  std::vector<SourceFile> files_;
  std::set<std::string> included_;
  std::set<std::string> folders_ = {""};
};

// --- the compiled model ---------------------------------------------------------------------

class NumberCheck {
 public:
  NumberCheck(const mjModel& m, const std::string& path) : m_(m), path_(path) {}

  // `count` objects of `type`, `width` numbers each from `values`
  void Values(int type, int count, const mjtNum* values, int width, std::string_view attribute) const {
    if (values == nullptr || width <= 0) return;
    for (int i = 0; i < count; ++i) {
      const mjtNum* v = values + static_cast<std::ptrdiff_t>(i) * width;
      bool finite = true;
      for (int k = 0; k < width; ++k) finite = finite && std::isfinite(v[k]);
      if (!finite) Fail(Name(type, i), attribute, v, width);
    }
  }

  // the model's options: `option: gravity is "0 0 nan"`
  void Option(const mjtNum* v, int width, std::string_view attribute) const {
    for (int k = 0; k < width; ++k) {
      if (!std::isfinite(v[k])) Fail("option", attribute, v, width);
    }
  }

  // each joint's stretch of qpos0, of its own length
  void Qpos0() const {
    for (int j = 0; j < m_.njnt; ++j) {
      const int width = m_.jnt_type[j] == mjJNT_FREE ? 7 : m_.jnt_type[j] == mjJNT_BALL ? 4 : 1;
      const mjtNum* v = m_.qpos0 + m_.jnt_qposadr[j];
      for (int k = 0; k < width; ++k) {
        if (!std::isfinite(v[k])) Fail(Name(mjOBJ_JOINT, j), "qpos0 (its ref)", v, width);
      }
    }
  }

  // a degree of freedom's numbers, named by its joint
  void Dofs(const mjtNum* values, std::string_view attribute) const {
    for (int d = 0; d < m_.nv; ++d) {
      if (!std::isfinite(values[d])) Fail(Name(mjOBJ_JOINT, m_.dof_jntid[d]), attribute, values + d, 1);
    }
  }

 private:
  std::string Name(int type, int id) const {
    const char* kind = mju_type2Str(type);
    const char* name = mj_id2name(&m_, type, id);
    return name != nullptr && *name != '\0' ? fmt::format("{} \"{}\"", kind, name) : fmt::format("{} {}", kind, id);
  }

  [[noreturn]] void Fail(const std::string& what, std::string_view attribute, const mjtNum* v, int width) const {
    std::vector<std::string> shown;
    for (int k = 0; k < width; ++k) shown.push_back(fmt::format("{:g}", v[k]));
    const std::string value = width == 1 ? shown.front() : fmt::format("\"{}\"", fmt::join(shown, " "));
    throw InputError(fmt::format("{}: {}: {} is {}, not a finite number: the model cannot be simulated", path_, what,
                                 attribute, value));
  }

  const mjModel& m_;
  const std::string& path_;
};

}  // namespace

void CheckModelSource(const std::string& path) { SourceCheck(path).Run(); }

void CheckModelNumbers(const mjModel& m, const std::string& path) {
  const NumberCheck c(m, path);
  const mjOption& o = m.opt;
  c.Option(&o.timestep, 1, "timestep");
  c.Option(o.gravity, 3, "gravity");
  c.Option(o.wind, 3, "wind");
  c.Option(o.magnetic, 3, "magnetic");
  c.Option(&o.density, 1, "density");
  c.Option(&o.viscosity, 1, "viscosity");
  c.Option(&o.impratio, 1, "impratio");
  c.Option(&o.tolerance, 1, "tolerance");
  c.Option(&o.o_margin, 1, "o_margin");
  c.Option(o.o_solref, mjNREF, "o_solref");
  c.Option(o.o_solimp, mjNIMP, "o_solimp");

  c.Values(mjOBJ_BODY, m.nbody, m.body_pos, 3, "pos");
  c.Values(mjOBJ_BODY, m.nbody, m.body_quat, 4, "quat");
  c.Values(mjOBJ_BODY, m.nbody, m.body_mass, 1, "mass");
  c.Values(mjOBJ_BODY, m.nbody, m.body_inertia, 3, "inertia");
  // finite masses whose sum overflows
  c.Values(mjOBJ_BODY, m.nbody, m.body_subtreemass, 1, "mass with the bodies below it");
  c.Values(mjOBJ_BODY, m.nbody, m.body_ipos, 3, "inertial pos");
  c.Values(mjOBJ_BODY, m.nbody, m.body_iquat, 4, "inertial quat");

  c.Values(mjOBJ_JOINT, m.njnt, m.jnt_pos, 3, "pos");
  c.Values(mjOBJ_JOINT, m.njnt, m.jnt_axis, 3, "axis");
  c.Values(mjOBJ_JOINT, m.njnt, m.jnt_range, 2, "range");
  c.Values(mjOBJ_JOINT, m.njnt, m.jnt_stiffness, 1, "stiffness");
  c.Values(mjOBJ_JOINT, m.njnt, m.jnt_margin, 1, "margin");
  c.Qpos0();
  c.Dofs(m.dof_damping, "damping");
  c.Dofs(m.dof_armature, "armature");
  c.Dofs(m.dof_frictionloss, "frictionloss");

  c.Values(mjOBJ_GEOM, m.ngeom, m.geom_size, 3, "size");
  c.Values(mjOBJ_GEOM, m.ngeom, m.geom_pos, 3, "pos");
  c.Values(mjOBJ_GEOM, m.ngeom, m.geom_quat, 4, "quat");
  c.Values(mjOBJ_GEOM, m.ngeom, m.geom_friction, 3, "friction");
  c.Values(mjOBJ_GEOM, m.ngeom, m.geom_margin, 1, "margin");
  c.Values(mjOBJ_SITE, m.nsite, m.site_pos, 3, "pos");
  c.Values(mjOBJ_SITE, m.nsite, m.site_quat, 4, "quat");
  c.Values(mjOBJ_SITE, m.nsite, m.site_size, 3, "size");

  c.Values(mjOBJ_TENDON, m.ntendon, m.tendon_range, 2, "range");
  c.Values(mjOBJ_TENDON, m.ntendon, m.tendon_stiffness, 1, "stiffness");
  c.Values(mjOBJ_TENDON, m.ntendon, m.tendon_damping, 1, "damping");
  c.Values(mjOBJ_EQUALITY, m.neq, m.eq_data, mjNEQDATA, "data");

  c.Values(mjOBJ_ACTUATOR, m.nu, m.actuator_gear, 6, "gear");
  c.Values(mjOBJ_ACTUATOR, m.nu, m.actuator_ctrlrange, 2, "ctrlrange");
  c.Values(mjOBJ_ACTUATOR, m.nu, m.actuator_forcerange, 2, "forcerange");
  c.Values(mjOBJ_ACTUATOR, m.nu, m.actuator_gainprm, mjNGAIN, "gainprm");
  c.Values(mjOBJ_ACTUATOR, m.nu, m.actuator_biasprm, mjNBIAS, "biasprm");
  c.Values(mjOBJ_ACTUATOR, m.nu, m.actuator_dynprm, mjNDYN, "dynprm");

  c.Values(mjOBJ_KEY, m.nkey, m.key_time, 1, "time");
  c.Values(mjOBJ_KEY, m.nkey, m.key_qpos, m.nq, "qpos");
  c.Values(mjOBJ_KEY, m.nkey, m.key_qvel, m.nv, "qvel");
  c.Values(mjOBJ_KEY, m.nkey, m.key_act, m.na, "act");
  c.Values(mjOBJ_KEY, m.nkey, m.key_ctrl, m.nu, "ctrl");
  c.Values(mjOBJ_KEY, m.nkey, m.key_mpos, 3 * m.nmocap, "mpos");
  c.Values(mjOBJ_KEY, m.nkey, m.key_mquat, 4 * m.nmocap, "mquat");
}

}  // namespace sigel::model
