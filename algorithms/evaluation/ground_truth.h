// Ground-truth maps from source to target vertices: the identity (same connectivity), a TOSCA .sym
// file (vertex i maps to line i, 1-based), or a pair of .vts files (row k of A corresponds to row k
// of B). Vertices absent from A.vts take the partner of the nearest source vertex that is present.
#pragma once

#include "algorithms/geometry/surface.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace isoring::ground_truth {

class TruthError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Map {
  std::vector<int> target_of;  // one entry per source vertex (file indices), -1 where unknown
  // vts: 1 for the source vertices A.vts names, whose target is given rather than filled from the
  // nearest named vertex (the dense protocol scores only these); empty for the other forms.
  std::vector<char> listed;
  std::string description;
  bool empty() const { return target_of.empty(); }
  bool is_listed(int v) const { return listed.empty() || listed[static_cast<size_t>(v)] != 0; }
};

// Parses a spec: "identity", "sym:FILE", "vts:A.vts,B.vts", or "" (no ground truth, an empty Map).
// Indices are those of the files the meshes were read from; the error node maps decimated meshes.
// `source` is used to fill vertices absent from a .vts file.
Map parse(const std::string& spec, const Surface& source, int n_target_vertices);

// Ground-truth files over this are refused before they are read.
constexpr std::uintmax_t kMaxTruthFileBytes = std::uintmax_t{512} << 20;

// 1-based vertex indices, one per line; refused with the file and line when malformed or out of range,
// and before opening when the path is not a regular file or is over kMaxTruthFileBytes.
std::vector<int> read_index_file(const std::string& path, int n_vertices);

}  // namespace isoring::ground_truth
