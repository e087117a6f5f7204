// SIGEL 1.3's link meshes (docs/sigel13.md): IndexedFaceSets of a VRML 2.0 file with their Transforms.
#include "sigel/sigel13/vrml_mesh.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sigel/common/error.h"

namespace sigel::sigel13 {
namespace {

constexpr const char* kSquare = R"(#VRML V2.0 utf8
# a unit square in z = 0 and a triangle, the square moved and scaled by its Transform
Transform {
  translation 1 2 3
  scale 2 2 2
  children [
    Shape {
      appearance Appearance { material Material { diffuseColor 1 0 0 } }
      geometry IndexedFaceSet {
        coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }
        coordIndex [ 0, 1, 2, 3, -1 ]
        solid FALSE
      }
    }
  ]
}
Shape { geometry DEF tri IndexedFaceSet { coord Coordinate { point [ 0 0 0 1 0 0 0 1 0 ] } coordIndex [ 0 1 2 ] } }
)";

std::string Error(const std::string& text) {
  try {
    ParseVrmlMesh(text, "x.wrl");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VrmlMesh, ReadsFaceSetsWithTheirTransformsAndSplitsPolygonsIntoFans) {
  const TriangleMesh m = ParseVrmlMesh(kSquare, "square.wrl");
  ASSERT_EQ(m.vertices.size(), 7u);
  ASSERT_EQ(m.triangles.size(), 3u);                           // the square as two, the triangle (no closing -1) as one
  EXPECT_EQ(m.vertices[2], (std::array<double, 3>{3, 4, 3}));  // (1, 1, 0) scaled by 2, moved by (1, 2, 3)
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 2, 3}));
  EXPECT_EQ(m.triangles[2], (std::array<int, 3>{4, 5, 6}));
  EXPECT_EQ(m.vertices[5], (std::array<double, 3>{1, 0, 0}));  // outside the Transform: as written
}

TEST(VrmlMesh, RotationAndCenterFollowTheVrmlOrder) {
  // a quarter turn about z through the centre (1, 0, 0): (2, 0, 0) goes to (1, 1, 0)
  const TriangleMesh m = ParseVrmlMesh(R"(#VRML V2.0 utf8
Transform { rotation 0 0 1 1.5707963267948966 center 1 0 0 children
  Shape { geometry IndexedFaceSet { coord Coordinate { point [ 2 0 0, 1 0 0, 1 0 1 ] } coordIndex [ 0 1 2 -1 ] } } })",
                                       "r.wrl");
  EXPECT_NEAR(m.vertices[0][0], 1.0, 1e-12);
  EXPECT_NEAR(m.vertices[0][1], 1.0, 1e-12);
  EXPECT_NEAR(m.vertices[0][2], 0.0, 1e-12);
}

TEST(VrmlMesh, UseRepeatsADefinedNode) {
  const TriangleMesh m = ParseVrmlMesh(R"(#VRML V2.0 utf8
DEF leg Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 2 ] } }
Transform { translation 0 0 5 children [ USE leg ] })",
                                       "u.wrl");
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.vertices[3][2], 5.0);
}

TEST(VrmlMesh, BadFilesNameTheFileAndLine) {
  EXPECT_NE(Error("solid { }").find("x.wrl:1: not a VRML 2.0 file"), std::string::npos);
  EXPECT_NE(
      Error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] }\n"
            "coordIndex [ 0 1 7 ] } }")
          .find("x.wrl:3: coordIndex 7 is beyond the 3 points of this IndexedFaceSet"),
      std::string::npos);
  EXPECT_NE(Error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 x ] } } }")
                .find("x.wrl:2: expected a number, found \"x\""),
            std::string::npos);
  EXPECT_NE(Error("#VRML V2.0 utf8\nTransform { children [ Shape {"), "");
  EXPECT_NE(Error("#VRML V2.0 utf8\nTransform { children [ USE nothing ] }").find("USE nothing: no node of that name"),
            std::string::npos);
  EXPECT_NE(Error("#VRML V2.0 utf8\nShape { }").find("holds no IndexedFaceSet"), std::string::npos);
  // USE doubling a group 30 times would be 2^30 shapes: refused while reading, not after
  std::string bomb =
      "#VRML V2.0 utf8\nDEF a0 Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] }"
      " coordIndex [ 0 1 2 ] } }\n";
  for (int i = 1; i <= 30; ++i)
    bomb += fmt::format("DEF a{} Group {{ children [ USE a{} USE a{} ] }}\n", i, i - 1, i - 1);
  EXPECT_NE(Error(bomb).find("expands to more than 20000 nodes (USE)"), std::string::npos) << Error(bomb);
  std::string deep = "#VRML V2.0 utf8\n";
  for (int i = 0; i < 100; ++i) deep += "Transform { children [ ";
  deep +=
      "Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 2 ] } }";
  for (int i = 0; i < 100; ++i) deep += " ] }";
  EXPECT_NE(Error(deep).find("nested deeper than 64 levels"), std::string::npos);
  // a node that uses itself ends at the depth limit, never in a stack overflow
  EXPECT_NE(Error("#VRML V2.0 utf8\nDEF a Transform { children [ USE a ] }").find("nested deeper"), std::string::npos);
}

// SIGEL 1.3's own walker meshes (../shared/sigel13; skipped where absent)
TEST(VrmlMesh, ReadsTheShippedWalkerMeshes) {
  const std::filesystem::path dir =
      std::filesystem::path(SIGEL_SOURCE_DIR) / ".." / "shared" / "sigel13" / "robots" / "walker";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir << " (SIGEL 1.3's robots)";
  int files = 0;  // every mesh of the walker, the insect and the hammer
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir.parent_path())) {
    if (entry.path().extension() != ".wrl") continue;
    ++files;
    const TriangleMesh m = ReadVrmlMesh(entry.path().string());
    EXPECT_GE(m.triangles.size(), 4u) << entry.path();
  }
  EXPECT_GE(files, 8);
  // leg.wrl: 12 points, 8 quadrilaterals and 4 triangles
  const TriangleMesh leg = ReadVrmlMesh((dir / "leg.wrl").string());
  EXPECT_EQ(leg.vertices.size(), 12u);
  EXPECT_EQ(leg.triangles.size(), 8u * 2 + 4u);
}

}  // namespace
}  // namespace sigel::sigel13
