#include "loaders/models/mesh.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.h"
#include "core/object_classes.h"
#include "loaders/models/point_set.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/test_data.h"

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

TEST(Mesh, BinaryPlyWhoseDataStartsWithANewlineByte) {
  // The first float's low byte is 0x0a ('\n'), right after "end_header\n": assimp 5.2.5 skips
  // that byte and reads every value one byte off (a real ycbv model, 040_large_marker in
  // millimetres, aborted in assimp's triangulation). Also after "end_header\r\n", which assimp
  // does not skip after, and a '\n' as the first two bytes.
  for (const std::string end : {"end_header\n", "end_header\r\n"}) {
    for (const uint8_t second : {uint8_t{0x1c}, uint8_t{0x0a}}) {
      std::string ply =
          "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
          "property float y\nproperty float z\nelement face 2\n"
          "property list uchar int vertex_indices\n" +
          end;
      float xyz[12] = {-1.78f, -11.132f, -9.207f, 50, 0, 0, 0, 80, 0, 0, 0, -25};
      uint8_t* first = reinterpret_cast<uint8_t*>(&xyz[0]);
      first[0] = 0x0a;
      first[1] = second;
      ply.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
      for (const std::array<int32_t, 3>& face : {std::array<int32_t, 3>{0, 1, 2}, {0, 2, 3}}) {
        ply += static_cast<char>(3);
        ply.append(reinterpret_cast<const char*>(face.data()), sizeof(int32_t) * 3);
      }
      std::istringstream in(ply);
      MeshLoadOptions options;
      options.join_identical_vertices = false;
      const TriangleMesh mesh = LoadMesh(in, "ply", "obj_000018.ply", options);
      ASSERT_EQ(mesh.vertices.size(), 4u);
      EXPECT_EQ(mesh.vertices[0].x(), static_cast<double>(xyz[0]));
      EXPECT_EQ(mesh.vertices[0].y(), static_cast<double>(xyz[1]));
      EXPECT_EQ(mesh.vertices[3].z(), -25.0);
      ASSERT_EQ(mesh.faces.size(), 2u);
      EXPECT_EQ(mesh.faces[1], Eigen::Vector3i(0, 2, 3));
    }
  }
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
    out << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
           "property float z\nend_header\nnot numbers\n";
  }
  try {
    LoadMesh(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": line 8: element vertex 0: expected 3 values"));
  }
  std::istringstream empty;
  testing_support::ExpectInputError([&] { LoadMesh(empty, "obj", "empty.obj"); }, {});
}

// What loaders/models/mesh_check.h refuses before assimp sees the bytes (each class of refusal
// once).
void ExpectRefused(const std::string& bytes, const std::string& hint, const std::string& message) {
  std::istringstream in(bytes);
  try {
    LoadMesh(in, hint, "m." + hint);
    ADD_FAILURE() << "expected InputError containing '" << message << "' for:\n" << bytes;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("m." + hint + ": " + message)) << bytes;
  }
}

const std::string kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kVertices = "0 0 0\n1 0 0\n0 1 0\n";

TEST(MeshRefusal, OnlyPlyAndObjByMagicAndExtension) {
  ExpectRefused("solid x\nendsolid x\n", "stl", "expected a mesh file named .ply or .obj");
  ExpectRefused("v 0 0 0\n", "ply", "line 1: expected the PLY magic line 'ply'");
  ExpectRefused(kPlyHeader + kVertices + "3 0 1 2\n", "obj",
                "line 1: expected a Wavefront OBJ, got a PLY file");
  std::istringstream upper(kPlyHeader + kVertices + "3 0 1 2\n");
  EXPECT_EQ(LoadMesh(upper, "PLY", "m.PLY").faces.size(), 1u);  // extensions ignore case
}

TEST(MeshRefusal, PlyHeaderOutsideWhatBopWrites) {
  ExpectRefused("ply\nformat binary_big_endian 1.0\nelement vertex 0\nend_header\n", "ply",
                "line 2: expected one 'format ascii 1.0' or 'format binary_little_endian 1.0'");
  ExpectRefused("ply\nformat ascii 1.0\nelement tristrips 1\nend_header\n", "ply",
                "line 3: expected 'element vertex N', then optionally 'element face N'");
  ExpectRefused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", "ply",
                "line 5: expected a vertex property 'y'");
  ExpectRefused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n", "ply",
                "expected a PLY header ending in 'end_header' in its first 64 kB");
  ExpectRefused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "ply",
                "line 4: expected 'property TYPE NAME' or 'property list");
  ExpectRefused("ply\n format ascii 1.0\nend_header\n", "ply",
                "line 2: expected a PLY header line, starting with its keyword");
  ExpectRefused(
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nend_header",
      "ply", "element vertex 0: expected the data the header declares, got the end");
  ExpectRefused("ply\nformat ascii 1.0\nmagic 1\nend_header\n", "ply",
                "line 3: expected format, element, property, comment or end_header, got 'magic'");
}

// Counts are checked against the data, so that no count makes assimp allocate or loop for more
// than the file holds.
TEST(MeshRefusal, PlyCountsBeyondTheData) {
  std::string ascii = kPlyHeader;
  ascii.replace(ascii.find("vertex 3"), 8, "vertex 2000000000");
  ExpectRefused(ascii + kVertices, "ply",
                "line 13: expected element vertex 3 of 2000000000, got the end of the file");
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2147483647\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  binary.append(12, '\0');
  ExpectRefused(binary, "ply",
                "element vertex 1: expected the data the header declares, got the end");
  ExpectRefused(kPlyHeader + kVertices + "3 0 1 2\n0 0 0\n", "ply",
                "line 14: expected the end of the file after the last element");
}

TEST(MeshRefusal, PlyFacesAndValues) {
  ExpectRefused(kPlyHeader + kVertices + "3 0 1 3\n", "ply",
                "line 13: element face 0: expected a face of 3 to 64 vertex indices, each below "
                "the vertex count, got index 3");
  ExpectRefused(kPlyHeader + kVertices + "2 0 1\n", "ply", "line 13: element face 0: expected");
  ExpectRefused(kPlyHeader + "0 0 0\n1 0 nan\n", "ply",
                "line 11: element vertex 1: expected 3 values, float 'z' is not a number");
  ExpectRefused(kPlyHeader + "0 0 0 0\n", "ply", "line 10: element vertex 0: expected 3 values");
  // bop_toolkit's per-face uvs: 2 values per corner (assimp would read past the corners).
  std::string texcoord = kPlyHeader;
  texcoord.insert(texcoord.find("end_header"), "property list uchar float texcoord\n");
  ExpectRefused(texcoord + kVertices + "3 0 1 2 8 0 0 1 0 0 1 1 1\n", "ply",
                "line 14: element face 0: expected a texcoord list of 2 values per corner (6), "
                "got 8");
  std::istringstream uv(texcoord + kVertices + "3 0 1 2 6 0 0 1 0 0 1\n");
  EXPECT_EQ(LoadMesh(uv, "ply", "m.ply").faces.size(), 1u);
  // Binary: 65 corners in a uint8-counted list.
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty uchar x\n"
      "property uchar y\nproperty uchar z\nelement face 1\n"
      "property list uchar uchar vertex_indices\nend_header\n";
  binary.append(3, '\0');
  binary += static_cast<char>(65);
  binary.append(65, '\0');
  ExpectRefused(binary, "ply", "element face 0: expected a face of 3 to 64 vertex indices");
}

TEST(MeshRefusal, ObjStatementsNumbersAndIndices) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  ExpectRefused(v + "curv 0 1 1 2\n", "obj", "line 4: expected an OBJ statement");
  ExpectRefused("v 0 0 zero\n", "obj", "line 1: expected 'v' and 3 (or 6, with a colour) numbers");
  ExpectRefused("vn 0 0\n", "obj", "line 1: expected 'vn' and 3 numbers");
  ExpectRefused(v + "f 1 2 4\n", "obj",
                "line 4: expected vertex indices from 1 to 3 or -3 to -1, got '4'");
  ExpectRefused(v + "f 1 2 -4\n", "obj",
                "line 4: expected vertex indices from 1 to 3 or -3 to -1, got '-4'");
  ExpectRefused("f 1 2 3\n" + v, "obj", "line 1: expected a vertex defined above '1'");
  ExpectRefused(v + "f 1 2 03\n", "obj",
                "line 4: expected vertex indices from 1 to 3 or -3 to -1, got '03'");
  ExpectRefused(v + "f 1/1 2/1 3/1\n", "obj", "line 4: expected a uv defined above '1/1'");
  ExpectRefused(v + "vn 0 0 1\nf 1 2 3\nf 1//1 2//1 3//1\n", "obj",
                "line 6: expected every face corner as v, v/vt, v//vn or v/vt/vn, the same in "
                "every face, got '1//1'");
  ExpectRefused(v + "f 1 2\n", "obj", "line 4: expected 'f' and 3 to 64 corners, got 2");
  std::string big = v + "f";
  for (int i = 0; i < 65; ++i) big += " 1";
  ExpectRefused(big + "\n", "obj", "line 4: expected 'f' and 3 to 64 corners, got 65");
  ExpectRefused(v + "# a comment \\\nf 1 2 3\n", "obj",
                "line 4: expected text without control bytes or '\\', got byte 0x5c");
  ExpectRefused(v + std::string("g a\0b\n", 6), "obj", "line 4: expected text without control");
  ExpectRefused(v + " f 1 2 3\n", "obj", "line 4: expected a statement at the start of the line");
}

// Negative (relative) indices and a .mtl that is not there are fine: mtllib never reaches
// assimp, which would open the file it names (a fuzzed "mtllib /dev/zero" would never end).
TEST(MeshRefusal, ObjRelativeIndicesAndMtllibAccepted) {
  std::istringstream in(
      "mtllib /dev/zero\nmtllib missing.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "usemtl material_0\ns off\nf -4 -3 -2\nf 2 4 3\n");
  const TriangleMesh mesh = LoadMesh(in, "obj", "m.obj");
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.faces.size(), 2u);
}

// The 21 YCB-Video meshes of the shared data: 16384 triangles each (counted with grep on the
// files' 'f' lines). Their bounding boxes match points.xyz's to within 0.8-11.0 mm per object
// (measured: 11.0 mm for 021_bleach_cleanser, 7.8 mm for 061_foam_brick, <= 5.4 mm for the
// others): these meshes are close to, not identical with, the dataset's own models.
TEST(Mesh, RealYcbvTexturedObjLoad) {
  const auto ycbv = testing_support::RealYcbvDir();
  if (!ycbv) GTEST_SKIP() << "no real YCB-Video data ($POSEBENCH_DATA/ycbv absent)";
  for (const std::string_view name : kYcbvClassNames) {
    const std::string dir = *ycbv + "/models/" + std::string(name);
    SCOPED_TRACE(dir);
    const TriangleMesh mesh = LoadMesh(dir + "/textured.obj");
    EXPECT_EQ(mesh.faces.size(), 16384u);
    if (name == "002_master_chef_can") {
      EXPECT_EQ(mesh.vertices.size(), 16141u);  // as before the checks (docs/formats-bop.md)
    }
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
