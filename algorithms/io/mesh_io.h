// Reading triangle meshes (OFF, PLY ascii/binary, OBJ), keeping the file's vertices, their order and
// every face: ASCII OFF and PLY by isoring's own readers (off_reader.h, ply_reader.h), OBJ and binary
// OFF through OpenMesh's. OpenMesh's own halfedge builder would split vertices at "complex edges"
// (inconsistently oriented or non-manifold faces) and so break vertex-indexed ground truth; here its
// readers fill plain arrays instead, and every defect is named.
#pragma once

#include "algorithms/geometry/surface.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace isoring::mesh_io {

// A file that cannot be used as a mesh; what() is "FILE: problem".
class MeshError : public std::runtime_error {
 public:
  MeshError(const std::string& file, const std::string& problem) : std::runtime_error(file + ": " + problem) {}
};

// Coordinates past this are refused: distances are kept in single precision, whose range ends at 3.4e38,
// and no mesh unit needs more.
constexpr double kMaxCoordinate = 1e30;

// "a coordinate of magnitude M, beyond ..." (or "... not finite") for an error message.
std::string coordinate_problem(double magnitude);

// A piece of a file for an error message: at most `n` bytes, anything not printable ASCII as \xNN.
std::string printable(const std::string& text, size_t n);

// Appends a polygon's fan of triangles (corners[0], corners[c], corners[c + 1]) to `faces`. A polygon
// that uses a vertex twice adds nothing: the problem is returned ("face F uses vertex V twice (a
// degenerate face)") for the caller to place in its message; "" when the polygon was added.
std::string add_polygon(const std::vector<int>& corners, long long face, std::vector<Face>& faces);

struct RawMesh {
  std::vector<Vec3> positions;
  std::vector<Face> faces;  // polygons are fan-triangulated
  std::vector<std::string> warnings;
};

struct LoadOptions {
  // Refuse files whose header announces more elements than this (they would allocate gigabytes).
  long long max_elements = 50'000'000;
};

// Reads and validates: unreadable or unknown files (and anything not a regular file: a FIFO would block),
// counts that lie, NaN/inf coordinates or ones beyond 1e30, indices out of range, faces with a repeated
// vertex, all-degenerate or empty meshes are refused with MeshError. Coordinates are kept in double
// precision (OFF, OBJ and ASCII PLY are parsed here; binary PLY as its properties are stored). Zero-area
// faces among good ones are kept with a warning (they carry no area and no geodesic path), as is a mesh
// so far from the origin that its shape keeps few significant digits. OpenMesh's own messages become
// warnings.
RawMesh read_mesh(const std::string& path, const LoadOptions& options = {});

struct Topology {
  int components = 0;
  int boundary_loops = 0;
  int boundary_edges = 0;
  int nonmanifold_edges = 0;   // edges with more than two faces
  int inconsistent_edges = 0;  // interior edges whose two faces disagree on orientation
  int isolated_vertices = 0;   // vertices in no face
};

Topology analyze(const Surface& surface);

// Flips faces so neighbours agree on orientation across each manifold edge (breadth-first per
// component). Returns how many faces were flipped. Non-orientable parts keep a few disagreements.
int orient_consistently(std::vector<Face>& faces);

}  // namespace isoring::mesh_io
