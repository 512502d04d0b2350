#include "mesh_bounds.hpp"

#include "gaitlab/robot/triangle_mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <utility>

namespace gaitlab {

namespace {

// Only a regular file with bytes in it: a URDF naming /dev/zero, a folder or a /proc file
// (regular, but of size 0, and some of them block when read) must not hang the import.
std::string why_unreadable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return "not a regular file";
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) return "an empty file";
  return "";
}

}  // namespace

std::variant<std::vector<Eigen::Vector3d>, std::string> read_mesh_vertices(
    const std::string& path) {
  if (std::string why = why_unreadable(path); !why.empty()) return why;
  Assimp::Importer importer;
  // Node transforms baked into the vertices, so they are in the mesh file's frame; the rest
  // of assimp's post-processing (normals, triangulation) points do not need.
  const aiScene* scene = importer.ReadFile(path, aiProcess_PreTransformVertices);
  if (scene == nullptr) return std::string(importer.GetErrorString());
  std::vector<Eigen::Vector3d> out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const Eigen::Vector3d x(p.x, p.y, p.z);
      if (!x.allFinite()) return std::string("a vertex has a non-finite coordinate");
      out.push_back(x);
    }
  }
  if (out.empty()) return std::string("the file holds no vertices");
  return out;
}

std::variant<MeshBounds, std::string> read_mesh_bounds(const std::string& path) {
  auto vertices = read_mesh_vertices(path);
  if (auto* why = std::get_if<std::string>(&vertices)) return std::move(*why);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  MeshBounds b{Eigen::Vector3d::Constant(kInf), Eigen::Vector3d::Constant(-kInf)};
  for (const Eigen::Vector3d& x : std::get<std::vector<Eigen::Vector3d>>(vertices)) {
    b.min = b.min.cwiseMin(x);
    b.max = b.max.cwiseMax(x);
  }
  return b;
}

std::variant<TriangleMesh, std::string> read_triangle_mesh(const std::string& path,
                                                           std::size_t max_triangles) {
  if (std::string why = why_unreadable(path); !why.empty()) return why;
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_PreTransformVertices | aiProcess_Triangulate |
                                  aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) return std::string(importer.GetErrorString());
  TriangleMesh out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const auto first = static_cast<std::uint32_t>(out.positions.size() / 3);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        return std::string("a vertex has a non-finite coordinate");
      out.positions.insert(out.positions.end(), {p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (unsigned k = 0; k < 3; ++k) out.indices.push_back(first + face.mIndices[k]);
    }
    if (out.indices.size() / 3 > max_triangles)
      return "more than " + std::to_string(max_triangles) + " triangles";
  }
  if (out.indices.empty()) return std::string("the file holds no triangles");
  return out;
}

}  // namespace gaitlab
