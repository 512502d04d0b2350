// The axis-aligned bounding box of a mesh file (STL, OBJ, COLLADA, ... whatever assimp
// reads), in the mesh's own frame: a URDF's mesh collision on the body is taken as this box.
// Assimp's headers stay inside mesh_bounds.cpp.
#pragma once

#include <Eigen/Core>
#include <string>
#include <variant>

namespace gaitlab {

struct MeshBounds {
  Eigen::Vector3d min, max;  // over every vertex of every mesh, node transforms applied
};

// The bounds, or why the file could not be read (not a regular file, a format assimp does
// not know, no vertices, a non-finite coordinate).
std::variant<MeshBounds, std::string> read_mesh_bounds(const std::string& path);

}  // namespace gaitlab
