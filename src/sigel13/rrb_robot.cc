#include "sigel/sigel13/rrb_robot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "src/sigel13/tokenizer.h"

namespace sigel::sigel13 {

namespace {

// the kind of `names` (kRrbJointKinds, ...) called `name`, if any
template <class Kind, std::size_t N>
std::optional<Kind> KindNamed(const std::array<std::string_view, N>& names, std::string_view name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<Kind>(it - names.begin());
}

// SIGEL 1.3's robot files: C and shell comments, and the statement punctuation
constexpr Lexicon kRrb{.punctuation = "{}(),;=", .c_comments = true};

class Parser {
 public:
  Parser(std::vector<Token> tokens, const std::string& source) : t_(std::move(tokens)), source_(source) {}

  RrbRobot Run() {
    while (Peek().kind != Token::kEnd) Entity();
    Check();
    return std::move(robot_);
  }

 private:
  const Token& Peek() const { return t_[pos_]; }
  const Token& Take() {
    const Token& t = t_[pos_];
    if (pos_ + 1 < t_.size()) ++pos_;
    return t;
  }
  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", source_, line, what));
  }
  void Expect(const char* punct) {
    if (Peek().kind != Token::kPunct || Peek().text != punct) {
      Fail(Peek().line, fmt::format("expected '{}', found \"{}\"", punct, Peek().text));
    }
    Take();
  }
  bool Accept(const char* punct) {
    if (Peek().kind != Token::kPunct || Peek().text != punct) return false;
    Take();
    return true;
  }
  std::string Name(const char* what) {
    if (Peek().kind != Token::kWord) Fail(Peek().line, fmt::format("expected {}, found \"{}\"", what, Peek().text));
    return Take().text;
  }
  double Number() {
    const Token& t = Peek();
    if (t.kind != Token::kNumber) Fail(t.line, fmt::format("expected a number, found \"{}\"", t.text));
    Take();
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(t.text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.text.size() || !std::isfinite(v)) Fail(t.line, fmt::format("\"{}\" is not a number", t.text));
    return v;
  }
  // the rest of a statement that sigel does not use
  void SkipStatement(int line, const std::string& what) {
    robot_.not_reproduced.push_back(fmt::format("{}:{}: {}", source_, line, what));
    while (!Accept(";")) {
      if (Peek().kind == Token::kEnd || (Peek().kind == Token::kPunct && Peek().text == "}")) {
        Fail(Peek().line, "expected ';'");
      }
      Take();
    }
  }
  void SkipBlock(int line, const std::string& what) {
    robot_.not_reproduced.push_back(fmt::format("{}:{}: {}", source_, line, what));
    Expect("{");
    for (int depth = 1; depth > 0;) {
      const Token& t = Take();
      if (t.kind == Token::kEnd) Fail(t.line, "the file ends inside a block");
      if (t.kind == Token::kPunct && t.text == "{") ++depth;
      if (t.kind == Token::kPunct && t.text == "}") --depth;
    }
  }

  void Entity() {
    const int line = Peek().line;
    const std::string what = Name("material, link, joint, drive or sensor");
    if (what == "material") return Material();
    if (what == "link") return Link(line);
    if (what == "joint") return Joint(line);
    if (what == "drive") return Drive(line);
    if (what == "sensor") return Sensor(line);
    if (what == "glue") {
      Name("a name");
      return SkipBlock(line, "glue: not reproduced (no joint-free weld between links)");
    }
    if (what == "scaleall" || what == "surface") {
      return SkipStatement(line, fmt::format("{}: not reproduced (ignored by SIGEL 1.3 too)", what));
    }
    Fail(line, fmt::format("\"{}\": not a statement of a SIGEL robot (material, link, joint, drive, sensor)", what));
  }

  void Material() {
    RrbMaterial m;
    m.line = Peek().line;
    m.name = Name("the material's name");
    Expect("{");
    while (!Accept("}")) {
      const int line = Peek().line;
      const std::string key = Name("a material property");
      if (key == "density") {
        m.density = Number();
        if (!(m.density > 0.0)) Fail(line, fmt::format("material {}: density must be positive", m.name));
        Expect(";");
      } else if (key == "colour" || key == "color") {
        for (int i = 0; i < 3; ++i) {
          const std::string channel = Name("red, green or blue");
          const auto at = std::string_view("red green blue").find(channel);
          if (channel != "red" && channel != "green" && channel != "blue") Fail(line, "colour: red, green, blue");
          const double v = Number();
          if (!(v >= 0.0 && v <= 1.0))
            Fail(line, fmt::format("material {}: colour {} {} is outside [0, 1]", m.name, channel, v));
          m.colour[at == 0 ? 0 : at == 4 ? 1 : 2] = v;
        }
        Expect(";");
      } else if (key == "friction" || key == "elasticity") {
        SkipStatement(line,
                      fmt::format("material {}: {} not reproduced (MuJoCo's contact model instead)", m.name, key));
      } else {
        Fail(line, fmt::format("material {}: unknown property \"{}\"", m.name, key));
      }
    }
    robot_.materials.push_back(m);
  }

  void Link(int line) {
    RrbLink l;
    l.line = line;
    l.name = Name("the link's name");
    Expect("{");
    while (!Accept("}")) {
      const int at = Peek().line;
      const std::string key = Name("a link property");
      if (key == "torso") {
        l.torso = true;
      } else if (key == "geometry") {
        if (Peek().kind != Token::kString) Fail(at, "geometry: expected a quoted .wrl file name");
        l.geometry = Take().text;
      } else if (key == "material") {
        l.material = Name("a material's name");
      } else if (key == "point") {
        const std::string name = Name("the point's name");
        Expect("=");
        Expect("(");
        std::array<double, 3> p{};
        for (int i = 0; i < 3; ++i) {
          if (i > 0) Expect(",");
          p[static_cast<std::size_t>(i)] = Number();
        }
        Expect(")");
        for (const auto& [known, unused] : l.points) {
          if (known == name) Fail(at, fmt::format("link {}: point {} is defined twice", l.name, name));
        }
        l.points.emplace_back(name, p);
      } else if (key == "no_collision") {
        SkipStatement(
            at, fmt::format("link {}: no_collision not needed (links never touch each other, in SIGEL as in sigel)",
                            l.name));
        continue;
      } else {
        Fail(at, fmt::format("link {}: unknown property \"{}\"", l.name, key));
      }
      Expect(";");
    }
    robot_.links.push_back(l);
  }

  RrbSide Side() {
    RrbSide s;
    s.link = Name("a link's name");
    Expect("(");
    s.base = Name("a point");
    Expect(",");
    s.dir = Name("a point");
    Expect(",");
    s.hand = Name("a point");
    Expect(")");
    return s;
  }

  void Joint(int line) {
    RrbJoint j;
    j.line = line;
    const std::string kind = Name("rotational, translational or cylindrical");
    const auto known = KindNamed<RrbJointKind>(kRrbJointKinds, kind);
    if (!known) Fail(line, fmt::format("joint {}: unknown kind ({})", kind, fmt::join(kRrbJointKinds, ", ")));
    j.kind = *known;
    j.name = Name("the joint's name");
    Expect("{");
    while (!Accept("}")) {
      const int at = Peek().line;
      const std::string key = Name("a joint property");
      if (key == "between") {
        j.a = Side();
        if (Name("and") != "and") Fail(at, fmt::format("joint {}: between A (...) and B (...)", j.name));
        j.b = Side();
      } else if (key == "minimal" || key == "minimal_rot") {
        j.minimal = Number();
      } else if (key == "maximal" || key == "maximal_rot") {
        j.maximal = Number();
      } else if (key == "init" || key == "init_rot") {
        j.init = Number();
      } else if (key.find("_trans") != std::string::npos) {
        SkipStatement(
            at, fmt::format("joint {}: {} not reproduced (the sliding part of a cylindrical joint)", j.name, key));
        continue;
      } else {
        Fail(at, fmt::format("joint {}: unknown property \"{}\"", j.name, key));
      }
      Expect(";");
    }
    if (j.a.link.empty()) Fail(line, fmt::format("joint {}: no \"between\"", j.name));
    if (j.kind == RrbJointKind::kCylindrical) {
      robot_.not_reproduced.push_back(
          fmt::format("{}:{}: joint {}: cylindrical, reproduced as its rotation only", source_, line, j.name));
    }
    robot_.joints.push_back(j);
  }

  void Drive(int line) {
    RrbDrive d;
    d.line = line;
    d.name = Name("the drive's name");
    Expect("{");
    while (!Accept("}")) {
      const int at = Peek().line;
      const std::string key = Name("a drive property");
      if (const auto kind = KindNamed<RrbDriveKind>(kRrbDriveKinds, key)) {
        d.kind = *kind;
        d.joint = Name("a joint's name");
      } else if (key == "minimalforce") {
        d.minimal_force = Number();
      } else if (key == "maximalforce") {
        d.maximal_force = Number();
      } else {
        Fail(at, fmt::format("drive {}: unknown property \"{}\"", d.name, key));
      }
      Expect(";");
    }
    if (d.joint.empty()) Fail(line, fmt::format("drive {}: names no joint (force JOINT;)", d.name));
    if (d.kind != RrbDriveKind::kForce) {
      robot_.not_reproduced.push_back(fmt::format("{}:{}: drive {}: a {} drive, reproduced as a force drive", source_,
                                                  line, d.name, sigel13::Name(d.kind)));
    }
    robot_.drives.push_back(d);
  }

  void Sensor(int line) {
    RrbSensor s;
    s.line = line;
    s.name = Name("the sensor's name");
    Expect("{");
    bool senses = false;
    while (!Accept("}")) {
      const int at = Peek().line;
      const std::string key = Name("joint, pitch, roll or contact");
      const auto kind = KindNamed<RrbSensorKind>(kRrbSensorKinds, key);
      if (!kind) Fail(at, fmt::format("sensor {}: unknown kind \"{}\"", s.name, key));
      if (senses) {
        Fail(at,
             fmt::format("sensor {}: senses {} already; one sensor senses one thing", s.name, sigel13::Name(s.kind)));
      }
      senses = true;
      s.kind = *kind;
      s.target = Name(s.kind == RrbSensorKind::kJoint ? "a joint's name" : "a link's name");
      Expect(";");
    }
    if (!senses) Fail(line, fmt::format("sensor {}: senses nothing", s.name));
    robot_.sensors.push_back(s);
  }

  // every name refers to something declared, and names one thing of its kind
  void Check() const {
    auto unique = [this](const auto& items, const char* kind) {
      for (std::size_t i = 0; i < items.size(); ++i) {
        for (std::size_t k = 0; k < i; ++k) {
          if (items[k].name == items[i].name) {
            Fail(items[i].line,
                 fmt::format("a second {} named {} (the first: line {})", kind, items[i].name, items[k].line));
          }
        }
      }
    };
    unique(robot_.materials, "material");
    unique(robot_.links, "link");
    unique(robot_.joints, "joint");
    unique(robot_.drives, "drive");
    unique(robot_.sensors, "sensor");
    for (const RrbJoint& j : robot_.joints) {
      if (j.name == "sigel_base") Fail(j.line, "joint sigel_base: the name of sigel's free joint of the torso");
    }
    for (const RrbLink& l : robot_.links) {
      if (l.name == "world") Fail(l.line, "link world: the name of MuJoCo's world body");
    }
    auto has = [](const auto& items, const std::string& name) {
      return std::any_of(items.begin(), items.end(), [&](const auto& x) { return x.name == name; });
    };
    const RrbLink* torso = nullptr;
    for (const RrbLink& l : robot_.links) {
      if (!has(robot_.materials, l.material))
        Fail(l.line, fmt::format("link {}: no material \"{}\"", l.name, l.material));
      if (l.geometry.empty()) Fail(l.line, fmt::format("link {}: no geometry", l.name));
      if (l.torso && torso != nullptr)
        Fail(l.line, fmt::format("link {}: a second torso (the first: {})", l.name, torso->name));
      if (l.torso) torso = &l;
    }
    if (robot_.links.empty()) throw InputError(fmt::format("{}: the robot has no links", source_));
    if (torso == nullptr) throw InputError(fmt::format("{}: no link is the torso (torso;)", source_));
    for (const RrbJoint& j : robot_.joints) {
      for (const RrbSide* s : {&j.a, &j.b}) {
        const auto link =
            std::find_if(robot_.links.begin(), robot_.links.end(), [&](const RrbLink& l) { return l.name == s->link; });
        if (link == robot_.links.end()) Fail(j.line, fmt::format("joint {}: no link \"{}\"", j.name, s->link));
        for (const std::string* p : {&s->base, &s->dir, &s->hand}) {
          const bool found =
              std::any_of(link->points.begin(), link->points.end(), [&](const auto& q) { return q.first == *p; });
          if (!found) Fail(j.line, fmt::format("joint {}: link {} has no point \"{}\"", j.name, link->name, *p));
        }
      }
    }
    for (const RrbDrive& d : robot_.drives) {
      if (!has(robot_.joints, d.joint)) Fail(d.line, fmt::format("drive {}: no joint \"{}\"", d.name, d.joint));
    }
    for (const RrbSensor& s : robot_.sensors) {
      const bool joint = s.kind == RrbSensorKind::kJoint;
      const bool ok = joint ? has(robot_.joints, s.target) : has(robot_.links, s.target);
      if (!ok)
        Fail(s.line, fmt::format("sensor {}: no {} \"{}\"", s.name, joint ? "joint" : "link", s.target));
    }
  }

  std::vector<Token> t_;
  const std::string& source_;
  std::size_t pos_ = 0;
  RrbRobot robot_;
};

}  // namespace

RrbRobot ParseRrb(std::string_view text, const std::string& source) {
  return Parser(Tokenize(text, source, kRrb), source).Run();
}

RrbRobot ReadRrb(const std::string& path) { return ParseRrb(ReadTextFile(path, "SIGEL robot"), path); }

}  // namespace sigel::sigel13
