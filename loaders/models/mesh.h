// Triangle meshes: YCB-Video models/<obj>/textured.obj and BOP models/obj_0000XX.ply, read by
// assimp once loaders/models/mesh_check.h has checked the bytes; and an ASCII OBJ writer (synthetic
// datasets). Assimp stays out of this header. Every reader has a stream overload and a path
// overload.
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace posebench {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  // object frame, metres once loaded with the right scale
  std::vector<Eigen::Vector3i> faces;     // 0-based indices into `vertices`, counter-clockwise
  std::vector<Eigen::Vector3d> normals;   // empty, or one normal per vertex, as in the file
  std::vector<Eigen::Vector2d> uvs;       // empty, or one texture coordinate per vertex
};

struct MeshLoadOptions {
  // Multiplies every coordinate once, at load: 0.001 turns BOP millimetres into metres.
  // Must be finite and > 0 (a programming error otherwise, not an input error).
  double scale = 1.0;
  // Assimp's OBJ importer makes one vertex per face corner (textured.obj: 49152 vertices for
  // 16384 triangles); true merges vertices equal in position, normal and uv (16141 for the
  // master chef can) and drops vertices no face uses. false keeps the importer's vertices as
  // they are: for a PLY file these are exactly the file's vertices, in file order, which is
  // what the BOP toolkit uses as model points.
  bool join_identical_vertices = true;
};

// Throws InputError naming the file when it cannot be read, when it is not a .ply (ascii or
// binary_little_endian) or .obj file consistent with itself (CheckPly, CheckObj), when assimp
// cannot import it, when it holds no vertex, or when a coordinate is not finite. Several meshes in
// one file are concatenated, each placed by its node transform. A PLY without faces is a point
// cloud; polygons (at most kMaxMeshPolygonCorners corners) are triangulated.
TriangleMesh LoadMesh(const std::string& path, double scale = 1.0);
TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options);
// `format_hint` is the file's extension ("obj", "ply", any case); `source` names the stream in
// errors. Materials are never read (mtllib lines are skipped), from a path or a stream.
TriangleMesh LoadMesh(std::istream& in, const std::string& format_hint, const std::string& source,
                      const MeshLoadOptions& options = {});

struct ObjWriteOptions {
  // When not empty: a "mtllib <mtl_file>" line, and "usemtl <material>" before the faces.
  std::string mtl_file;
  std::string material = "material_0";
  // Comment written as the first line ("# <comment>") when not empty.
  std::string comment;
};

// ASCII Wavefront OBJ: "v x y z" per vertex (shortest text that reads back to the same double),
// "vt u v" and "vn x y z" when the mesh has them (one per vertex), then "f a b c" with 1-based
// indices ("f a/a/a b/b/b c/c/c" style when uvs or normals are present). The path overload
// writes atomically (WriteFileAtomically). POSEBENCH_CHECKs that normals/uvs are empty or one
// per vertex and that face indices are in range.
void WriteObj(const TriangleMesh& mesh, std::ostream& out, const ObjWriteOptions& options = {});
void WriteObj(const TriangleMesh& mesh, const std::string& path,
              const ObjWriteOptions& options = {});

}  // namespace posebench
