// ASCII OFF in all its header variants, read here rather than by OpenMesh's reader, which takes the
// numbers as one stream and so reads a vertex's colour as the next vertex when the header and the lines
// disagree (an "NOFF" file without normals came out with 28 times the area). Here each vertex and face
// is one line and its numbers are counted against what the header announces:
//   [ST][C][N][4][n]OFF   then, for n, the dimension; then VERTICES FACES [EDGES] (on the same line or
//                         the next ones); each vertex x y z [w if 4] [nx ny nz if N] [colour if C: 1, 3
//                         or 4 numbers] [s t if ST]; each face n i1 .. in [colour: 0, 1, 3 or 4 numbers].
// '#' starts a comment anywhere; blank lines are skipped. Coordinates are kept in double precision.
#pragma once

#include "algorithms/io/mesh_io.h"

#include <string>

namespace isoring::mesh_io {

struct OffKeyword {
  bool texcoords = false, colours = false, normals = false, homogeneous = false, dimension_line = false;
  bool binary = false;  // "OFF BINARY": read_binary_off
};

// The first content line's keyword; throws MeshError "not an OFF file" when it is none of the variants.
OffKeyword read_off_keyword(const std::string& path, const std::string& text);

// The whole ASCII file, already read into `text`; throws MeshError naming the line for anything the
// header and the lines disagree on, and for counts over `max_elements`.
RawMesh read_ascii_off(const std::string& path, const std::string& text, long long max_elements);

// "OFF BINARY" as OpenMesh writes it (and read it, before isoring read it here): after the keyword
// line, little-endian int32 vertex, face and edge counts, float32 x y z per vertex, then per face an
// int32 corner count and that many int32 indices. Every count is checked against the bytes left
// before it is used, so no count can make the reader loop past the file's end (OpenMesh's reader
// hung on one, found by fuzzing).
RawMesh read_binary_off(const std::string& path, const std::string& text, long long max_elements);

}  // namespace isoring::mesh_io
