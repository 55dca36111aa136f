#include "loaders/mesh.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.h"
#include "core/object_classes.h"
#include "core/test_data.h"
#include "loaders/point_set.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("mesh_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TriangleMesh Tetrahedron() {
  TriangleMesh mesh;
  mesh.vertices = {{0.0, 0.0, 0.0}, {0.1, 0.0, 0.0}, {0.0, 0.1, 0.0}, {0.0, 0.0, 0.123456789}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

// Assimp stores floats: compare each face corner's coordinates.
void ExpectSameCorners(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t f = 0; f < a.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT((a.vertices[a.faces[f][k]] - b.vertices[b.faces[f][k]]).norm(), 1e-7)
          << "face " << f << " corner " << k;
    }
  }
}

TEST(Mesh, ObjWriterTextIsExact) {
  std::ostringstream out;
  ObjWriteOptions options;
  options.mtl_file = "textured.mtl";
  options.comment = "tetra";
  WriteObj(Tetrahedron(), out, options);
  EXPECT_EQ(out.str(),
            "# tetra\nmtllib textured.mtl\nv 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.123456789\n"
            "usemtl material_0\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
}

TEST(Mesh, ObjRoundTripThroughAssimpStream) {
  const TriangleMesh mesh = Tetrahedron();
  std::stringstream text;
  WriteObj(mesh, text);
  const TriangleMesh joined = LoadMesh(text, "obj", "tetra.obj");
  EXPECT_EQ(joined.vertices.size(), 4u);  // corners merged back
  ExpectSameCorners(mesh, joined);
  text.clear();
  text.seekg(0);
  MeshLoadOptions options;
  options.join_identical_vertices = false;
  const TriangleMesh corners = LoadMesh(text, "obj", "tetra.obj", options);
  EXPECT_EQ(corners.vertices.size(), 12u);  // assimp's OBJ importer: one vertex per corner
  ExpectSameCorners(mesh, corners);
}

TEST(Mesh, ObjWithUvsNormalsAndMtlThroughPath) {
  TriangleMesh mesh = Tetrahedron();
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    mesh.uvs.emplace_back(0.25 * static_cast<double>(i), 0.5);
    mesh.normals.push_back(mesh.vertices[i].normalized().allFinite() ? mesh.vertices[i].normalized()
                                                                     : Eigen::Vector3d::UnitZ());
  }
  const fs::path dir = FreshDir("uv");
  {
    std::ofstream mtl(dir / "textured.mtl");
    mtl << "newmtl material_0\nKd 1 1 1\n";
  }
  ObjWriteOptions options;
  options.mtl_file = "textured.mtl";
  const std::string path = (dir / "textured.obj").string();
  WriteObj(mesh, path, options);
  const TriangleMesh back = LoadMesh(path, 2.0);
  ASSERT_EQ(back.vertices.size(), 4u);
  ASSERT_EQ(back.normals.size(), 4u);
  ASSERT_EQ(back.uvs.size(), 4u);
  TriangleMesh scaled = mesh;
  for (Eigen::Vector3d& v : scaled.vertices) v *= 2.0;
  ExpectSameCorners(scaled, back);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT((back.uvs[back.faces[f][k]] - mesh.uvs[mesh.faces[f][k]]).norm(), 1e-6);
      EXPECT_LT((back.normals[back.faces[f][k]] - mesh.normals[mesh.faces[f][k]]).norm(), 1e-6);
    }
  }
}

TEST(Mesh, PlyInMillimetresKeepsFileVerticesInOrder) {
  // Vertex 4 is used by no face: a BOP model's points are all of the file's vertices.
  std::istringstream ply(
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n100 0 0\n0 100 0\n100 100 0\n50 50 50\n3 0 1 2\n3 1 3 2\n");
  MeshLoadOptions options;
  options.scale = 0.001;
  options.join_identical_vertices = false;
  const TriangleMesh mesh = LoadMesh(ply, "ply", "obj_000001.ply", options);
  ASSERT_EQ(mesh.vertices.size(), 5u);
  EXPECT_TRUE(mesh.vertices[1].isApprox(Eigen::Vector3d(0.1, 0.0, 0.0)));
  EXPECT_TRUE(mesh.vertices[4].isApprox(Eigen::Vector3d(0.05, 0.05, 0.05)));
  ASSERT_EQ(mesh.faces.size(), 2u);
  EXPECT_EQ(mesh.faces[1], Eigen::Vector3i(1, 3, 2));
  EXPECT_TRUE(mesh.normals.empty());
}

// BOP's models_eval/*.ply are binary little-endian.
TEST(Mesh, BinaryPly) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float xyz[12] = {-50, 0, 0, 50, 0, 0, 0, 80, 0, 0, 0, -25};
  ply.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
  ply += static_cast<char>(3);
  const int32_t face[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(face), sizeof(face));
  std::istringstream in(ply);
  MeshLoadOptions options;
  options.scale = 0.001;
  options.join_identical_vertices = false;
  const TriangleMesh mesh = LoadMesh(in, "ply", "obj_000001.ply", options);
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_TRUE(mesh.vertices[2].isApprox(Eigen::Vector3d(0.0, 0.08, 0.0)));
  EXPECT_TRUE(mesh.vertices[3].isApprox(Eigen::Vector3d(0.0, 0.0, -0.025)));
  ASSERT_EQ(mesh.faces.size(), 1u);
  EXPECT_EQ(mesh.faces[0], Eigen::Vector3i(0, 1, 2));
}

TEST(Mesh, PlyPointCloudWithoutFaces) {
  std::istringstream ply(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6\n7 8 9\n");
  MeshLoadOptions options;
  options.join_identical_vertices = false;
  const TriangleMesh mesh = LoadMesh(ply, "ply", "points.ply", options);
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_TRUE(mesh.faces.empty());
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(7, 8, 9));
}

TEST(Mesh, ErrorsNameTheFile) {
  try {
    LoadMesh("no/such/model.obj");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no/such/model.obj: cannot open file"));
  }
  const fs::path dir = FreshDir("garbage");
  const std::string path = (dir / "broken.ply").string();
  {
    std::ofstream out(path);
    out << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\nnot numbers\n";
  }
  try {
    LoadMesh(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": expected a mesh file assimp can import"));
  }
  std::istringstream empty;
  EXPECT_THROW(LoadMesh(empty, "obj", "empty.obj"), InputError);
}

// The 21 YCB-Video meshes of the shared data: 16384 triangles each (counted with grep on the
// files' 'f' lines). Their bounding boxes match points.xyz's to within 0.8-11.0 mm per object
// (measured: 11.0 mm for 021_bleach_cleanser, 7.8 mm for 061_foam_brick, <= 5.4 mm for the
// others): these meshes are close to, not identical with, the dataset's own models.
TEST(Mesh, RealYcbvTexturedObjLoad) {
  const auto ycbv = RealYcbvDir();
  if (!ycbv) GTEST_SKIP() << "no real YCB-Video data ($POSEBENCH_DATA/ycbv absent)";
  for (const std::string_view name : kYcbvClassNames) {
    const std::string dir = *ycbv + "/models/" + std::string(name);
    SCOPED_TRACE(dir);
    const TriangleMesh mesh = LoadMesh(dir + "/textured.obj");
    EXPECT_EQ(mesh.faces.size(), 16384u);
    EXPECT_GT(mesh.vertices.size(), 8000u);
    EXPECT_EQ(mesh.normals.size(), mesh.vertices.size());
    EXPECT_EQ(mesh.uvs.size(), mesh.vertices.size());
    Eigen::Vector3d mesh_min = Eigen::Vector3d::Constant(1e9);
    Eigen::Vector3d mesh_max = -mesh_min;
    for (const Eigen::Vector3d& v : mesh.vertices) {
      mesh_min = mesh_min.cwiseMin(v);
      mesh_max = mesh_max.cwiseMax(v);
    }
    Eigen::Vector3d points_min = Eigen::Vector3d::Constant(1e9);
    Eigen::Vector3d points_max = -points_min;
    for (const Eigen::Vector3d& p : ReadPointsXyz(dir + "/points.xyz")) {
      points_min = points_min.cwiseMin(p);
      points_max = points_max.cwiseMax(p);
    }
    const double gap = std::max((mesh_min - points_min).cwiseAbs().maxCoeff(),
                                (mesh_max - points_max).cwiseAbs().maxCoeff());
    RecordProperty(std::string(name) + "_bbox_gap_m", std::to_string(gap));
    EXPECT_LT(gap, 0.012) << "bounding boxes differ by " << gap << " m";
  }
}

}  // namespace
}  // namespace posebench
