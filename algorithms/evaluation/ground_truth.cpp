#include "algorithms/evaluation/ground_truth.h"
#include "algorithms/geometry/sampling.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace isoring::ground_truth {

std::vector<int> read_index_file(const std::string& path, int n_vertices) {
  // Checked before opening: a FIFO would block, a device never end. A line per vertex of the largest
  // mesh the loader takes (50 million) fits well under the limit.
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw TruthError(path + ": the ground-truth file is not a regular file (a FIFO, a device or a folder)");
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxTruthFileBytes)
    throw TruthError(fmt::format("{}: the ground-truth file has {} bytes, over the limit of {} MiB", path, size,
                                 kMaxTruthFileBytes >> 20));
  std::ifstream in(path);
  if (!in) throw TruthError(path + ": cannot open the ground-truth file");
  std::vector<int> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    long long v = 0;
    std::string rest;
    if (!(ls >> v) || (ls >> rest))
      throw TruthError(fmt::format("{}:{}: expected one vertex index, got \"{}\"", path, number, line.substr(0, 40)));
    if (v < 1 || v > n_vertices)
      throw TruthError(fmt::format("{}:{}: vertex index {} is out of range 1..{} (the indices are 1-based)", path,
                                   number, v, n_vertices));
    out.push_back(static_cast<int>(v - 1));
  }
  if (out.empty()) throw TruthError(path + ": the ground-truth file is empty");
  return out;
}

Map parse(const std::string& spec, const Surface& source, int n_target) {
  Map map;
  const int n_source = source.n_vertices();
  if (spec.empty()) return map;
  if (spec == "identity") {
    if (n_source != n_target)
      throw TruthError(fmt::format("identity ground truth needs meshes with the same vertex count, got {} and {}",
                                   n_source, n_target));
    map.target_of.resize(n_source);
    for (int v = 0; v < n_source; ++v) map.target_of[v] = v;
    map.description = "identity";
    return map;
  }
  if (spec.rfind("sym:", 0) == 0) {
    const std::string path = spec.substr(4);
    std::vector<int> sym = read_index_file(path, n_target);
    if (static_cast<int>(sym.size()) != n_source)
      throw TruthError(
          fmt::format("{}: has {} lines, but the source mesh has {} vertices", path, sym.size(), n_source));
    map.target_of = std::move(sym);
    map.description = spec;
    return map;
  }
  if (spec.rfind("vts:", 0) == 0) {
    const std::string rest = spec.substr(4);
    const size_t comma = rest.find(',');
    if (comma == std::string::npos) throw TruthError("vts ground truth is vts:A.vts,B.vts, got \"" + spec + "\"");
    const std::string a_path = rest.substr(0, comma), b_path = rest.substr(comma + 1);
    std::vector<int> a = read_index_file(a_path, n_source);
    std::vector<int> b = read_index_file(b_path, n_target);
    if (a.size() != b.size())
      throw TruthError(fmt::format("{} has {} rows but {} has {}; row k of one must correspond to row k of the other",
                                   a_path, a.size(), b_path, b.size()));
    // The first row that names a vertex gives its partner.
    std::vector<int> partner(n_source, -1);
    for (size_t k = 0; k < a.size(); ++k)
      if (partner[a[k]] < 0) partner[a[k]] = b[k];
    std::vector<char> labelled(n_source, 0);
    for (int v = 0; v < n_source; ++v) labelled[v] = partner[v] >= 0;
    std::vector<int> nearest = sampling::nearest_labelled(source, labelled);
    map.target_of.resize(n_source);
    for (int v = 0; v < n_source; ++v) map.target_of[v] = nearest[v] >= 0 ? partner[nearest[v]] : -1;
    map.listed = std::move(labelled);
    map.description = spec;
    return map;
  }
  throw TruthError("unknown ground truth \"" + spec + "\"; expected identity, sym:FILE, vts:A.vts,B.vts or empty");
}

}  // namespace isoring::ground_truth
