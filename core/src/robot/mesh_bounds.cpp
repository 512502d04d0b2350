#include "mesh_bounds.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdint>
#include <filesystem>
#include <limits>

namespace gaitlab {

std::variant<MeshBounds, std::string> read_mesh_bounds(const std::string& path) {
  std::error_code ec;
  // Only a regular file with bytes in it: a URDF naming /dev/zero, a folder or a /proc file
  // (regular, but of size 0, and some of them block when read) must not hang the import.
  if (!std::filesystem::is_regular_file(path, ec)) return std::string("not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) return std::string("an empty file");
  Assimp::Importer importer;
  // Node transforms baked into the vertices, so the box is in the mesh file's frame; the
  // rest of assimp's post-processing (normals, triangulation) a bounding box does not need.
  const aiScene* scene = importer.ReadFile(path, aiProcess_PreTransformVertices);
  if (scene == nullptr) return std::string(importer.GetErrorString());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  MeshBounds b{Eigen::Vector3d::Constant(kInf), Eigen::Vector3d::Constant(-kInf)};
  std::size_t vertices = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const Eigen::Vector3d x(p.x, p.y, p.z);
      if (!x.allFinite()) return std::string("a vertex has a non-finite coordinate");
      b.min = b.min.cwiseMin(x);
      b.max = b.max.cwiseMax(x);
      ++vertices;
    }
  }
  if (vertices == 0) return std::string("the file holds no vertices");
  return b;
}

}  // namespace gaitlab
