// What the URDF importer reads of a mesh file (STL, OBJ, COLLADA, ... whatever assimp
// reads), in the mesh's own frame: its vertices (a leg's far end, where a foot without a
// sphere is put) and their axis-aligned bounding box (a mesh collision on the body is taken
// as this box). Assimp's headers stay inside mesh_bounds.cpp.
#pragma once

#include <Eigen/Core>
#include <string>
#include <variant>
#include <vector>

namespace gaitlab {

struct MeshBounds {
  Eigen::Vector3d min, max;  // over every vertex of every mesh, node transforms applied
};

// Every vertex of every mesh, node transforms applied, or why the file could not be read (as
// read_mesh_bounds).
std::variant<std::vector<Eigen::Vector3d>, std::string> read_mesh_vertices(const std::string& path);

// The bounds, or why the file could not be read (not a regular file, a format assimp does
// not know, no vertices, a non-finite coordinate).
std::variant<MeshBounds, std::string> read_mesh_bounds(const std::string& path);

}  // namespace gaitlab
