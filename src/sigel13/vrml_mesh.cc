#include "sigel/sigel13/vrml_mesh.h"

#include <cctype>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "src/sigel13/tokenizer.h"

namespace sigel::sigel13 {

namespace {

// VRML 97's lexical rules as far as SIGEL 1.3's meshes use them: commas are white space, and a
// word is anything between delimiters (numbers such as 1e-3 or -.5 included)
constexpr Lexicon kVrml{.punctuation = "{}[]", .separators = ",", .string_escapes = true, .free_words = true};

// an affine map: x -> m x + t
struct Affine {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double t[3] = {0, 0, 0};

  std::array<double, 3> Apply(const std::array<double, 3>& p) const {
    std::array<double, 3> q{};
    for (std::size_t r = 0; r < 3; ++r) q[r] = m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + t[r];
    return q;
  }
  // this after `inner`
  Affine Then(const Affine& inner) const {
    Affine out;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        out.m[r][c] = m[r][0] * inner.m[0][c] + m[r][1] * inner.m[1][c] + m[r][2] * inner.m[2][c];
      out.t[r] = m[r][0] * inner.t[0] + m[r][1] * inner.t[1] + m[r][2] * inner.t[2] + t[r];
    }
    return out;
  }
};

Affine Rotation(double x, double y, double z, double angle) {
  Affine a;
  const double n = std::sqrt(x * x + y * y + z * z);
  if (!(n > 0.0) || angle == 0.0) return a;
  x /= n;
  y /= n;
  z /= n;
  const double c = std::cos(angle), s = std::sin(angle), k = 1.0 - c;
  const double r[3][3] = {{c + x * x * k, x * y * k - z * s, x * z * k + y * s},
                          {y * x * k + z * s, c + y * y * k, y * z * k - x * s},
                          {z * x * k - y * s, z * y * k + x * s, c + z * z * k}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a.m[i][j] = r[i][j];
  }
  return a;
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string source) : tokens_(std::move(tokens)), source_(std::move(source)) {}

  TriangleMesh Run() {
    while (Peek().kind != Token::kEnd) Node(Affine{}, 0);
    return std::move(mesh_);
  }

 private:
  const Token& Peek(std::size_t ahead = 0) const { return tokens_[std::min(pos_ + ahead, tokens_.size() - 1)]; }
  const Token& Take() {
    const Token& t = tokens_[pos_];
    if (pos_ + 1 < tokens_.size()) ++pos_;
    return t;
  }
  [[noreturn]] void Fail(const Token& at, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", source_, at.line, what));
  }
  void Expect(char punct) {
    if (!Peek().Is(punct)) Fail(Peek(), fmt::format("expected {}, found \"{}\"", punct, Peek().text));
    Take();
  }
  double Number() {
    const Token& t = Peek();
    if (t.kind != Token::kNumber) Fail(t, fmt::format("expected a number, found \"{}\"", t.text));
    Take();
    try {
      std::size_t used = 0;
      const double v = std::stod(t.text, &used);
      if (used != t.text.size() || !std::isfinite(v)) throw std::invalid_argument(t.text);
      return v;
    } catch (const std::exception&) {
      Fail(t, fmt::format("\"{}\" is not a number", t.text));
    }
  }
  // from an opening bracket or brace to its match, whatever is inside
  void SkipBalanced() {
    int depth = 0;
    do {
      const Token& t = Take();
      if (t.kind == Token::kEnd) Fail(t, "the file ends inside a node or a list");
      if (t.Is('{') || t.Is('[')) ++depth;
      if (t.Is('}') || t.Is(']')) --depth;
    } while (depth > 0);
  }
  // a field's value that sigel does not use
  void SkipValue() {
    const Token& t = Peek();
    if (t.Is('[')) return SkipBalanced();
    if (t.kind == Token::kWord && (t.text == "DEF" || t.text == "USE")) {
      Take();
      Take();
      if (t.text == "DEF") SkipValue();
      return;
    }
    if (t.kind == Token::kWord && Peek(1).Is('{')) {
      Take();
      return SkipBalanced();
    }
    if (t.kind == Token::kWord || t.kind == Token::kString) {
      Take();
      return;
    }
    if (t.kind != Token::kNumber) Fail(t, fmt::format("unexpected \"{}\"", t.text));
    while (Peek().kind == Token::kNumber) Take();
  }

  void Node(const Affine& xf, int depth) {
    if (depth > kMaxVrmlNesting) Fail(Peek(), fmt::format("nodes nested deeper than {} levels", kMaxVrmlNesting));
    // USE repeats a node: a few lines can expand to an exponential number of them
    if (++nodes_ > kMaxVrmlNodes) Fail(Peek(), fmt::format("expands to more than {} nodes (USE)", kMaxVrmlNodes));
    const Token& first = Peek();
    if (first.kind != Token::kWord) Fail(first, fmt::format("expected a node, found \"{}\"", first.text));
    if (first.text == "USE") {
      Take();
      const Token& name = Take();
      const auto found = defs_.find(name.text);
      if (found == defs_.end()) Fail(name, fmt::format("USE {}: no node of that name was defined before", name.text));
      const std::size_t resume = pos_;
      pos_ = found->second;
      Node(xf, depth + 1);
      pos_ = resume;
      return;
    }
    if (first.text == "DEF") {
      Take();
      const Token& name = Take();
      defs_[name.text] = pos_;
      return Node(xf, depth);
    }
    const std::string type = Take().text;
    if (!Peek().Is('{')) Fail(Peek(), fmt::format("expected {{ after {}", type));
    if (type == "Transform" || type == "Group") return Grouping(type == "Transform", xf, depth);
    if (type == "Shape") return Shape(xf, depth);
    if (type == "IndexedFaceSet") return FaceSet(xf);
    SkipBalanced();  // no geometry in it
  }

  void Grouping(bool transform, const Affine& outer, int depth) {
    Expect('{');
    double translation[3] = {0, 0, 0}, scale[3] = {1, 1, 1}, center[3] = {0, 0, 0};
    double rotation[4] = {0, 0, 1, 0};
    std::size_t children = 0;
    bool have_children = false;
    while (!Peek().Is('}')) {
      const Token& field = Take();
      if (field.kind == Token::kEnd) Fail(field, "the file ends inside a node");
      if (transform && field.text == "translation") {
        for (double& v : translation) v = Number();
      } else if (transform && field.text == "scale") {
        for (double& v : scale) v = Number();
      } else if (transform && field.text == "center") {
        for (double& v : center) v = Number();
      } else if (transform && field.text == "rotation") {
        for (double& v : rotation) v = Number();
      } else if (transform && field.text == "scaleOrientation") {
        double so[4];
        for (double& v : so) v = Number();
        if (so[3] != 0.0) Fail(field, "scaleOrientation is not reproduced; bake it into the points");
      } else if (field.text == "children") {
        have_children = true;
        children = pos_;
        SkipValue();  // read once the transform is complete
      } else {
        SkipValue();
      }
    }
    const std::size_t end = pos_;
    // x -> T C R S (-C) x
    Affine local;
    const Affine r = Rotation(rotation[0], rotation[1], rotation[2], rotation[3]);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) local.m[i][j] = r.m[i][j] * scale[j];
    }
    for (int i = 0; i < 3; ++i) {
      local.t[i] = translation[i] + center[i];
      for (int j = 0; j < 3; ++j) local.t[i] -= local.m[i][j] * center[j];
    }
    const Affine xf = outer.Then(local);
    if (have_children) {
      pos_ = children;
      if (Peek().Is('[')) {
        Take();
        while (!Peek().Is(']')) {
          if (Peek().kind == Token::kEnd) Fail(Peek(), "the file ends inside a list of children");
          Node(xf, depth + 1);
        }
      } else {
        Node(xf, depth + 1);
      }
      pos_ = end;
    }
    Expect('}');
  }

  void Shape(const Affine& xf, int depth) {
    Expect('{');
    while (!Peek().Is('}')) {
      const Token& field = Take();
      if (field.kind == Token::kEnd) Fail(field, "the file ends inside a Shape");
      if (field.text == "geometry") {
        Node(xf, depth + 1);
      } else {
        SkipValue();
      }
    }
    Take();
  }

  void FaceSet(const Affine& xf) {
    const int line = Peek().line;
    Expect('{');
    std::vector<std::array<double, 3>> points;
    std::vector<long> index;
    std::vector<int> index_lines;
    while (!Peek().Is('}')) {
      const Token& field = Take();
      if (field.kind == Token::kEnd) Fail(field, "the file ends inside an IndexedFaceSet");
      if (field.text == "coord") {
        if (Peek().text == "DEF") {
          Take();
          Take();
        }
        if (Peek().text != "Coordinate") Fail(Peek(), "coord: expected a Coordinate node");
        Take();
        Expect('{');
        while (!Peek().Is('}')) {
          const Token& f = Take();
          if (f.kind == Token::kEnd) Fail(f, "the file ends inside a Coordinate");
          if (f.text != "point") {
            SkipValue();
            continue;
          }
          Expect('[');
          while (!Peek().Is(']')) {
            std::array<double, 3> p{};
            for (double& v : p) v = Number();
            points.push_back(xf.Apply(p));
          }
          Take();
        }
        Take();
      } else if (field.text == "coordIndex") {
        Expect('[');
        while (!Peek().Is(']')) {
          index_lines.push_back(Peek().line);
          const double v = Number();
          if (v != std::floor(v) || std::abs(v) > 1e9) Fail(tokens_[pos_ - 1], "coordIndex: not an index");
          index.push_back(static_cast<long>(v));
        }
        Take();
      } else {
        SkipValue();
      }
    }
    Take();
    if (mesh_.vertices.size() + points.size() > kMaxVrmlVertices) {
      throw InputError(fmt::format("{}:{}: the mesh expands to more than {} points", source_, line, kMaxVrmlVertices));
    }
    const auto base = static_cast<int>(mesh_.vertices.size());
    mesh_.vertices.insert(mesh_.vertices.end(), points.begin(), points.end());
    std::vector<int> polygon;
    index.push_back(-1);
    index_lines.push_back(index_lines.empty() ? line : index_lines.back());
    for (std::size_t i = 0; i < index.size(); ++i) {
      if (index[i] >= 0) {
        if (index[i] >= static_cast<long>(points.size())) {
          throw InputError(fmt::format("{}:{}: coordIndex {} is beyond the {} points of this IndexedFaceSet", source_,
                                       index_lines[i], index[i], points.size()));
        }
        polygon.push_back(base + static_cast<int>(index[i]));
        continue;
      }
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
        mesh_.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
      polygon.clear();
    }
  }

  std::vector<Token> tokens_;
  std::string source_;
  std::size_t pos_ = 0;
  std::map<std::string, std::size_t> defs_;  // name -> the token where its node begins
  std::size_t nodes_ = 0;                    // nodes read, repeats by USE included
  TriangleMesh mesh_;
};

}  // namespace

TriangleMesh ParseVrmlMesh(std::string_view text, const std::string& source) {
  if (text.substr(0, 10) != "#VRML V2.0") {
    throw InputError(fmt::format("{}:1: not a VRML 2.0 file (it must begin with \"#VRML V2.0\")", source));
  }
  TriangleMesh mesh = Parser(Tokenize(text, source, kVrml), source).Run();
  if (mesh.triangles.empty()) throw InputError(fmt::format("{}: holds no IndexedFaceSet with a polygon", source));
  return mesh;
}

TriangleMesh ReadVrmlMesh(const std::string& path) { return ParseVrmlMesh(ReadTextFile(path, "VRML mesh"), path); }

}  // namespace sigel::sigel13
