// The link geometry of SIGEL 1.3's robots (docs/sigel13.md): the IndexedFaceSet meshes of a VRML 2.0
// (.wrl) file as one triangle mesh, in the file's coordinates with every Transform applied.
// Polygons are split into triangle fans. Nodes without geometry (Appearance, Material, ...) are
// skipped; DEF names are kept and USE repeats the node.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace sigel::sigel13 {

struct TriangleMesh {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<int, 3>> triangles;  // indices into vertices
};

// throws InputError naming the file and line: syntax errors, an index outside the points,
// nesting deeper than kMaxVrmlNesting, more nodes or points than the bounds below (USE repeats
// a node, so a small file can describe an exponential mesh)
TriangleMesh ParseVrmlMesh(std::string_view text, const std::string& source);
TriangleMesh ReadVrmlMesh(const std::string& path);

inline constexpr int kMaxVrmlNesting = 64;
inline constexpr std::size_t kMaxVrmlNodes = 20'000;
inline constexpr std::size_t kMaxVrmlVertices = 200'000;

}  // namespace sigel::sigel13
