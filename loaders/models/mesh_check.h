// The checks LoadMesh (loaders/models/mesh.h) makes on a mesh file's bytes before assimp sees them:
// assimp's importers trust their input (fuzzing found out-of-bounds writes in the OBJ importer
// and element counts it allocates for blindly), so only the two formats posebench reads get
// through, and only when every statement, count and index is consistent with the file.
// docs/formats-bop.md, "Meshes", lists what is accepted.
#pragma once

#include <string>
#include <string_view>

namespace posebench {

// Polygons of more corners are refused: assimp triangulates each polygon in quadratic time.
inline constexpr int kMaxMeshPolygonCorners = 64;

enum class MeshFormat { kPly, kObj };

// The format of `bytes` named `source`: PLY when they start with the PLY magic line ("ply"),
// OBJ when `extension` (lower case, without the dot) is "obj" and they do not. Throws
// InputError for any other extension, for a ".ply" without the magic and for an ".obj" with it.
MeshFormat DetectMeshFormat(std::string_view bytes, const std::string& extension,
                            const std::string& source);

// Throws InputError naming `source`, the line (or, for binary PLY, the element) and what was
// expected, unless `bytes` is a PLY file (format ascii 1.0 or binary_little_endian 1.0) whose
// elements are `vertex` (with x, y, z) and optionally `face` (a vertex_indices list of 3 to
// kMaxMeshPolygonCorners indices below the vertex count), with exactly the declared data.
// Returns the offset of a binary file's data (the byte after the 'end_header' line), or
// std::string_view::npos for an ASCII file.
size_t CheckPly(std::string_view bytes, const std::string& source);

// Throws InputError unless `bytes` is a Wavefront OBJ made of comments and v, vt, vn, f, g, o,
// s, usemtl and mtllib statements whose numbers parse and whose face indices refer to
// vertices, uvs and normals defined above. Returns the text assimp may read: the same lines
// without mtllib (materials are not used, and assimp would open the named file).
std::string CheckObj(std::string_view bytes, const std::string& source);

}  // namespace posebench
