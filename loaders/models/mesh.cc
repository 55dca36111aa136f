#include "loaders/models/mesh.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Importer.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "loaders/models/mesh_check.h"

namespace posebench {
namespace {

struct MeshBuilder {
  TriangleMesh mesh;
  bool all_normals = true;
  bool all_uvs = true;
};

void AppendMesh(const aiMesh& in, const aiMatrix4x4& transform, const std::string& source,
                double scale, MeshBuilder* builder) {
  TriangleMesh& out = builder->mesh;
  const int offset = static_cast<int>(out.vertices.size());
  const bool identity = transform.IsIdentity();
  aiMatrix3x3 normal_transform(transform);
  normal_transform.Inverse().Transpose();
  builder->all_normals = builder->all_normals && in.HasNormals();
  builder->all_uvs = builder->all_uvs && in.HasTextureCoords(0);
  for (unsigned i = 0; i < in.mNumVertices; ++i) {
    aiVector3D v = in.mVertices[i];
    if (!identity) v = transform * v;
    const Eigen::Vector3d x(v.x, v.y, v.z);
    if (!x.allFinite()) {
      throw InputError(
          source, fmt::format("vertex {}", out.vertices.size()),
          fmt::format("expected finite coordinates, got ({}, {}, {})", x.x(), x.y(), x.z()));
    }
    out.vertices.push_back(x * scale);
    if (builder->all_normals) {
      aiVector3D n = in.mNormals[i];
      if (!identity) n = normal_transform * n;
      out.normals.emplace_back(n.x, n.y, n.z);
    }
    if (builder->all_uvs) {
      out.uvs.emplace_back(in.mTextureCoords[0][i].x, in.mTextureCoords[0][i].y);
    }
  }
  for (unsigned f = 0; f < in.mNumFaces; ++f) {
    const aiFace& face = in.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines: vertices only
    for (unsigned k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= in.mNumVertices) {
        throw InputError(source, fmt::format("face {}", out.faces.size()),
                         fmt::format("expected vertex indices below {}, got {}", in.mNumVertices,
                                     face.mIndices[k]));
      }
    }
    out.faces.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                           offset + static_cast<int>(face.mIndices[1]),
                           offset + static_cast<int>(face.mIndices[2]));
  }
}

void Visit(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
           const std::string& source, double scale, std::vector<bool>* used, MeshBuilder* builder) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const unsigned index = node.mMeshes[i];
    if (index >= scene.mNumMeshes) continue;
    (*used)[index] = true;
    AppendMesh(*scene.mMeshes[index], transform, source, scale, builder);
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    Visit(scene, *node.mChildren[c], transform, source, scale, used, builder);
  }
}

TriangleMesh FromScene(const aiScene* scene, const Assimp::Importer& importer,
                       const std::string& source, const MeshLoadOptions& options) {
  if (scene == nullptr) {
    throw InputError(
        source, "",
        fmt::format("expected a mesh file assimp can import: {}", importer.GetErrorString()));
  }
  MeshBuilder builder;
  std::vector<bool> used(scene->mNumMeshes, false);
  if (scene->mRootNode != nullptr) {
    Visit(*scene, *scene->mRootNode, aiMatrix4x4(), source, options.scale, &used, &builder);
  }
  // Meshes no node places (some point-cloud importers) are taken as they are.
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    if (!used[i]) AppendMesh(*scene->mMeshes[i], aiMatrix4x4(), source, options.scale, &builder);
  }
  if (builder.mesh.vertices.empty()) {
    throw InputError(source, "", "expected a mesh with at least one vertex, got none");
  }
  if (!builder.all_normals) builder.mesh.normals.clear();
  if (!builder.all_uvs) builder.mesh.uvs.clear();
  return std::move(builder.mesh);
}

unsigned ImportFlags(const MeshLoadOptions& options) {
  POSEBENCH_CHECK_MSG(std::isfinite(options.scale) && options.scale > 0.0,
                      fmt::format("expected a finite mesh scale > 0, got {}", options.scale));
  // No aiProcess_ValidateDataStructure: it rejects point clouds (a PLY of vertices only); face
  // indices are range-checked in AppendMesh instead.
  unsigned flags = aiProcess_Triangulate;
  if (options.join_identical_vertices) flags |= aiProcess_JoinIdenticalVertices;
  return flags;
}

}  // namespace

TriangleMesh LoadMesh(const std::string& path, double scale) {
  MeshLoadOptions options;
  options.scale = scale;
  return LoadMesh(path, options);
}

TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "cannot open file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::string extension = std::filesystem::path(path).extension().string();
  if (!extension.empty()) extension.erase(0, 1);  // the dot
  return LoadMesh(in, extension, path, options);
}

TriangleMesh LoadMesh(std::istream& in, const std::string& format_hint, const std::string& source,
                      const MeshLoadOptions& options) {
  const unsigned flags = ImportFlags(options);
  std::string extension = format_hint;
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(source, "", "cannot read stream");
  if (bytes.empty()) throw InputError(source, "", "expected a mesh file, got an empty file");
  // Assimp reads only bytes checked here (loaders/models/mesh_check.h), in the format they were
  // checked as: the hint names exactly one importer.
  if (DetectMeshFormat(bytes, extension, source) == MeshFormat::kPly) {
    const size_t body = CheckPly(bytes, source);
    // Assimp 5.2.5's PLY importer skips one '\n' after an 'end_header' line that ends in a bare
    // '\n' (not after "\r\n"): binary data whose first byte is 0x0a (a first float whose low
    // byte is 10) would be read one byte off, silently wrong or aborting in its triangulation.
    // A '\n' of our own there is the one it skips (loaders/models/mesh_test.cc).
    if (body != std::string::npos && body >= 2 && bytes[body - 1] == '\n' &&
        bytes[body - 2] != '\r') {
      bytes.insert(body, 1, '\n');
    }
  } else {
    bytes = CheckObj(bytes, source);
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, extension.c_str());
  return FromScene(scene, importer, source, options);
}

void WriteObj(const TriangleMesh& mesh, std::ostream& out, const ObjWriteOptions& options) {
  const size_t n = mesh.vertices.size();
  POSEBENCH_CHECK(mesh.normals.empty() || mesh.normals.size() == n);
  POSEBENCH_CHECK(mesh.uvs.empty() || mesh.uvs.size() == n);
  if (!options.comment.empty()) out << "# " << options.comment << "\n";
  if (!options.mtl_file.empty()) out << "mtllib " << options.mtl_file << "\n";
  for (const Eigen::Vector3d& v : mesh.vertices) {
    out << fmt::format("v {} {} {}\n", v.x(), v.y(), v.z());
  }
  for (const Eigen::Vector2d& t : mesh.uvs) out << fmt::format("vt {} {}\n", t.x(), t.y());
  for (const Eigen::Vector3d& v : mesh.normals) {
    out << fmt::format("vn {} {} {}\n", v.x(), v.y(), v.z());
  }
  if (!options.mtl_file.empty()) out << "usemtl " << options.material << "\n";
  const bool has_uv = !mesh.uvs.empty();
  const bool has_normal = !mesh.normals.empty();
  for (const Eigen::Vector3i& f : mesh.faces) {
    out << "f";
    for (int k = 0; k < 3; ++k) {
      POSEBENCH_CHECK(f[k] >= 0 && static_cast<size_t>(f[k]) < n);
      const int i = f[k] + 1;
      if (has_uv && has_normal) {
        out << fmt::format(" {0}/{0}/{0}", i);
      } else if (has_uv) {
        out << fmt::format(" {0}/{0}", i);
      } else if (has_normal) {
        out << fmt::format(" {0}//{0}", i);
      } else {
        out << " " << i;
      }
    }
    out << "\n";
  }
}

void WriteObj(const TriangleMesh& mesh, const std::string& path, const ObjWriteOptions& options) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteObj(mesh, out, options); });
}

}  // namespace posebench
