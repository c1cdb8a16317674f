// PLY (ASCII and binary, either byte order), read here rather than by OpenMesh's reader, which loses
// its place on faces that carry a second list (a texture-coordinate list after vertex_indices gave the
// next face no vertices), loops forever on some malformed headers, and narrows double coordinates to
// float. Every element and property the header declares is read or skipped by its type; the vertices'
// x, y, z are kept in double precision and the faces' vertex_indices (or vertex_index) list is the face.
#pragma once

#include "algorithms/io/mesh_io.h"

#include <string>

namespace isoring::mesh_io {

// The whole file, already read into `bytes`; throws MeshError naming the header line, the data line
// (ASCII) or the element (binary) for anything malformed, truncated, or counts over `max_elements`.
RawMesh read_ply(const std::string& path, const std::string& bytes, long long max_elements);

}  // namespace isoring::mesh_io
