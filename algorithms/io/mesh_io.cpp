#include "algorithms/io/mesh_io.h"

#include "algorithms/geometry/edge_faces.h"

#include "algorithms/io/off_reader.h"
#include "algorithms/io/openmesh_messages.h"
#include "algorithms/io/ply_reader.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numeric>
#include <sstream>

namespace isoring::mesh_io {

// At most `n` bytes, anything not printable ASCII as \xNN, so a binary file's bytes neither garble the
// terminal nor break the JSON the run folder holds.
std::string printable(const std::string& text, size_t n) {
  std::string out;
  for (unsigned char c : text.substr(0, n)) {
    if (c >= 32 && c < 127)
      out += static_cast<char>(c);
    else
      out += fmt::format("\\x{:02x}", c);
  }
  return out;
}

std::string coordinate_problem(double magnitude) {
  if (!std::isfinite(magnitude)) return "a coordinate that is not finite";
  return fmt::format(
      "a coordinate of magnitude {:.3g}, beyond the {:.0e} isoring computes with (the distance maps are "
      "single precision); scale the mesh down",
      magnitude, kMaxCoordinate);
}

std::string add_polygon(const std::vector<int>& corners, long long face, std::vector<Face>& faces) {
  std::vector<int> sorted = corners;
  std::sort(sorted.begin(), sorted.end());
  if (auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
    return fmt::format("face {} uses vertex {} twice (a degenerate face)", face, *twice);
  for (size_t c = 1; c + 1 < corners.size(); ++c) faces.push_back({corners[0], corners[c], corners[c + 1]});
  return "";
}

namespace {

std::string quoted(const std::string& text, size_t n) { return printable(text, n); }

// Collects what OpenMesh's readers parse into plain arrays; no halfedge structure is built, so
// nothing is split or dropped. Problems are remembered and reported after the read.
class ArrayImporter : public OpenMesh::IO::BaseImporter {
 public:
  std::vector<Vec3> positions;
  std::vector<Face> faces;
  std::string problem;
  long long polygons = 0;
  long long announced_vertices = -1, announced_faces = -1;

  using VH = OpenMesh::VertexHandle;
  using FH = OpenMesh::FaceHandle;
  using HH = OpenMesh::HalfedgeHandle;

  VH add_vertex(const OpenMesh::Vec3f& p) override { return push(Vec3(p[0], p[1], p[2])); }
  VH add_vertex(const OpenMesh::Vec3d& p) override { return push(Vec3(p[0], p[1], p[2])); }
  VH add_vertex() override { return push(Vec3::Zero()); }
  HH add_edge(VH, VH) override { return HH(); }
  FH add_face(const VHandles& ids) override {
    ++polygons;
    if (!problem.empty()) return FH();
    const long long n = static_cast<long long>(positions.size());
    if (ids.size() < 3) {
      problem = fmt::format("face {} has {} vertices; a face needs at least 3", polygons - 1, ids.size());
      return FH();
    }
    for (const auto& h : ids)
      if (h.idx() < 0 || h.idx() >= n) {
        problem = fmt::format("face {} uses vertex index {}, but the file has {} vertices (valid: 0..{})", polygons - 1,
                              h.idx(), n, n - 1);
        return FH();
      }
    for (size_t a = 0; a < ids.size(); ++a)
      for (size_t b = a + 1; b < ids.size(); ++b)
        if (ids[a] == ids[b]) {
          problem = fmt::format("face {} uses vertex {} twice (a degenerate face)", polygons - 1, ids[a].idx());
          return FH();
        }
    for (size_t k = 1; k + 1 < ids.size(); ++k) faces.push_back({ids[0].idx(), ids[k].idx(), ids[k + 1].idx()});
    return FH(static_cast<int>(faces.size()) - 1);
  }
  FH add_face(HH) override { return FH(); }
  void add_face_texcoords(FH, VH, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(FH, VH, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(FH, int) override {}
  void set_point(VH v, const OpenMesh::Vec3f& p) override {
    if (v.idx() >= 0 && v.idx() < static_cast<int>(positions.size())) positions[v.idx()] = Vec3(p[0], p[1], p[2]);
  }
  void set_halfedge(VH, HH) override {}
  void set_normal(VH, const OpenMesh::Vec3f&) override {}
  void set_normal(VH, const OpenMesh::Vec3d&) override {}
  void set_color(VH, const OpenMesh::Vec3uc&) override {}
  void set_color(VH, const OpenMesh::Vec4uc&) override {}
  void set_color(VH, const OpenMesh::Vec3f&) override {}
  void set_color(VH, const OpenMesh::Vec4f&) override {}
  void set_texcoord(VH, const OpenMesh::Vec2f&) override {}
  void set_status(VH, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(HH, HH) override {}
  void set_face(HH, FH) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HH, const OpenMesh::Vec2f&) override {}
  void set_texcoord(VH, const OpenMesh::Vec3f&) override {}
  void set_texcoord(HH, const OpenMesh::Vec3f&) override {}
  void set_status(HH, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_normal(FH, const OpenMesh::Vec3f&) override {}
  void set_normal(FH, const OpenMesh::Vec3d&) override {}
  void set_color(FH, const OpenMesh::Vec3uc&) override {}
  void set_color(FH, const OpenMesh::Vec4uc&) override {}
  void set_color(FH, const OpenMesh::Vec3f&) override {}
  void set_color(FH, const OpenMesh::Vec4f&) override {}
  void set_status(FH, const OpenMesh::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}
  bool is_triangle_mesh() const override { return false; }
  void reserve(unsigned int nv, unsigned int, unsigned int nf) override {
    announced_vertices = nv;
    announced_faces = nf;
  }
  size_t n_vertices() const override { return positions.size(); }
  size_t n_faces() const override { return faces.size(); }
  size_t n_edges() const override { return 0; }

 private:
  VH push(const Vec3& p) {
    positions.push_back(p);
    return VH(static_cast<int>(positions.size()) - 1);
  }
};

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool is_number_token(const std::string& t) {
  if (t.empty()) return false;
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}

struct Counts {
  long long vertices = -1;
  long long faces = -1;
  long long min_bytes = 0;      // smallest file that could hold the announced elements
  std::vector<Vec3> positions;  // OBJ: the vertices in double precision, as the file has them
};

// OBJ has no header: every line is checked here, since OpenMesh's OBJ reader aborts the process on
// some malformed faces (found by fuzzing). Vertices are "v x y z [w]"; faces "f" with 3 or more
// corners "i", "i/t", "i//n" or "i/t/n", positive (1-based) or negative (relative) indices in range.
void check_obj(const std::string& path, std::istream& in, Counts& c) {
  auto is_int = [](const std::string& t) {
    size_t i = (!t.empty() && t[0] == '-') ? 1 : 0;
    return i < t.size() && t.find_first_not_of("0123456789", i) == std::string::npos && t.size() - i <= 12;
  };
  long long vertices = 0, faces = 0;
  std::string line;
  for (long long line_no = 1; std::getline(in, line); ++line_no) {
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key) || key[0] == '#') continue;
    std::vector<std::string> words;
    for (std::string w; ls >> w;) words.push_back(w);
    auto fail = [&](const std::string& why) {
      return MeshError(path, fmt::format("line {} (\"{}\"): {}", line_no, quoted(line, 60), why));
    };
    if (key == "v") {
      if (words.size() < 3 || words.size() > 4) throw fail("a vertex is \"v x y z\"");
      for (const auto& w : words)
        if (!is_number_token(w)) throw fail(fmt::format("\"{}\" is not a number", quoted(w, 20)));
      c.positions.emplace_back(std::strtod(words[0].c_str(), nullptr), std::strtod(words[1].c_str(), nullptr),
                               std::strtod(words[2].c_str(), nullptr));
      // Said here: OpenMesh's reader drops a vertex whose coordinate overflows a float, and the faces
      // after it would then be blamed for a vertex index.
      if (const double m = c.positions.back().cwiseAbs().maxCoeff(); !(m <= kMaxCoordinate))
        throw fail(coordinate_problem(m));
      ++vertices;
    } else if (key == "f") {
      if (words.size() < 3) throw fail("a face needs at least 3 corners");
      for (const auto& w : words) {
        const std::string index = w.substr(0, w.find('/'));
        bool ok = is_int(index);
        // The texture and normal parts: "i/t", "i//n", "i/t/n".
        if (ok && index.size() < w.size()) {
          const std::string rest = w.substr(index.size() + 1);
          const size_t slash = rest.find('/');
          const std::string t = rest.substr(0, slash), n = slash == std::string::npos ? "" : rest.substr(slash + 1);
          ok = (t.empty() ? slash != std::string::npos : is_int(t)) && (slash == std::string::npos || is_int(n));
        }
        if (!ok) throw fail(fmt::format("\"{}\" is not a face corner (i, i/t, i//n or i/t/n)", quoted(w, 20)));
        const long long i = std::strtoll(index.c_str(), nullptr, 10);
        if (i == 0 || i > vertices || -i > vertices)
          throw fail(fmt::format("vertex index {} is out of range: {} vertices come before this face", i, vertices));
      }
      ++faces;
    } else if (key != "vn" && key != "vt" && key != "vp" && key != "g" && key != "o" && key != "s" && key != "usemtl" &&
               key != "mtllib" && key != "l" && key != "p") {
      throw fail(
          fmt::format("\"{}\" is not an OBJ statement this reader takes (v, f, vn, vt, g, o, s, usemtl, "
                      "mtllib)",
                      quoted(key, 20)));
    }
  }
  c.vertices = vertices;
  c.faces = faces;
}

// Reads the element counts a header announces, so that lies and absurd sizes are caught before
// OpenMesh's readers loop over them.
Counts announced_counts(const std::string& path, const std::string& ext) {
  Counts c;
  std::ifstream in(path, std::ios::binary);
  if (ext == ".obj") check_obj(path, in, c);
  return c;
}

}  // namespace

namespace {

// OBJ, through OpenMesh's reader after the checks above.
RawMesh read_with_openmesh(const std::string& path, const std::string& ext, long long size,
                           const LoadOptions& options) {
  Counts counts = announced_counts(path, ext);
  if (counts.vertices > options.max_elements || counts.faces > options.max_elements)
    throw MeshError(path, fmt::format("the header announces {} vertices and {} faces, more than the limit of {}",
                                      counts.vertices, counts.faces, options.max_elements));
  if (counts.min_bytes > size)
    throw MeshError(path, fmt::format("the header announces {} vertices and {} faces, but the file has only {} bytes "
                                      "(truncated, or the counts are wrong)",
                                      counts.vertices, counts.faces, size));

  ArrayImporter importer;
  OpenMesh::IO::Options opt;
  bool ok = false;
  std::vector<std::string> messages;
  try {
    // OpenMesh's readers are process-wide singletons that keep parse state in members (the PLY reader
    // does): two loads at once, as the source and target branches do, would corrupt each other.
    static std::mutex reader_mutex;
    std::lock_guard lock(reader_mutex);
    start_collecting_openmesh_messages();
    ok = OpenMesh::IO::IOManager().read(path, importer, opt);
    messages = take_openmesh_messages();
  } catch (const std::exception& e) {
    throw MeshError(path, std::string("the reader failed: ") + e.what());
  }
  if (!importer.problem.empty()) throw MeshError(path, importer.problem);
  if (!ok)
    throw MeshError(path, "OpenMesh's reader could not parse the file (garbled or truncated data)" +
                              (messages.empty() ? std::string() : ": " + messages.back()));

  RawMesh raw;
  raw.positions = std::move(importer.positions);
  raw.faces = std::move(importer.faces);
  for (auto& m : messages) raw.warnings.push_back("OpenMesh: " + m);
  if (counts.vertices >= 0 && static_cast<long long>(raw.positions.size()) != counts.vertices)
    throw MeshError(path, fmt::format("the header announces {} vertices, but {} were read (truncated?)",
                                      counts.vertices, raw.positions.size()));
  if (counts.faces >= 0 && importer.polygons != counts.faces)
    throw MeshError(path, fmt::format("the header announces {} faces, but {} were read (truncated?)", counts.faces,
                                      importer.polygons));
  if (!counts.positions.empty() && counts.positions.size() == raw.positions.size())
    raw.positions = std::move(counts.positions);
  return raw;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw MeshError(path, "cannot read the file");
  return text.str();
}

}  // namespace

RawMesh read_mesh(const std::string& path, const LoadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw MeshError(path, "no such file");
  if (fs::is_directory(path, ec)) throw MeshError(path, "is a directory, not a mesh file");
  // Never opened: a FIFO blocks until someone writes, a device may never end.
  if (fs::is_fifo(path, ec)) throw MeshError(path, "is a FIFO (named pipe), not a mesh file; give a regular file");
  if (!fs::is_regular_file(path, ec))
    throw MeshError(path, "is not a regular file (a device or a socket), not a mesh file");
  const std::string ext = lower_extension(path);
  if (ext != ".off" && ext != ".ply" && ext != ".obj")
    throw MeshError(path, fmt::format("unknown mesh format \"{}\"; expected .off, .ply or .obj", ext));
  const long long size = static_cast<long long>(fs::file_size(path, ec));
  if (ec) throw MeshError(path, "cannot read the file: " + ec.message());
  if (size == 0) throw MeshError(path, "the file is empty");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw MeshError(path, "cannot open the file (permissions?)");
  }

  RawMesh raw;
  if (ext == ".off") {
    std::string text = read_text(path);
    const OffKeyword keyword = read_off_keyword(path, text);
    if (!keyword.binary) {
      raw = read_ascii_off(path, text, options.max_elements);
    } else {
      if (keyword.texcoords || keyword.colours || keyword.normals || keyword.homogeneous || keyword.dimension_line)
        throw MeshError(path, "binary OFF variants (NOFF, COFF, ... BINARY) are not read; only \"OFF BINARY\"");
      raw = read_binary_off(path, text, options.max_elements);
    }
  } else if (ext == ".ply") {
    raw = read_ply(path, read_text(path), options.max_elements);
  } else {
    raw = read_with_openmesh(path, ext, size, options);
  }

  if (raw.positions.empty()) throw MeshError(path, "the mesh has no vertices");
  if (raw.faces.empty()) throw MeshError(path, "the mesh has no faces");
  double largest = 0;
  Vec3 low = raw.positions[0], high = raw.positions[0];
  for (size_t i = 0; i < raw.positions.size(); ++i) {
    const Vec3& p = raw.positions[i];
    if (!p.allFinite())
      throw MeshError(path, fmt::format("vertex {} has a coordinate that is not finite ({}, {}, {}), or one beyond the "
                                        "range of the file's number type",
                                        i, p.x(), p.y(), p.z()));
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate)
      throw MeshError(path, fmt::format("vertex {} has {}", i, coordinate_problem(p.cwiseAbs().maxCoeff())));
    largest = std::max(largest, p.cwiseAbs().maxCoeff());
    low = low.cwiseMin(p), high = high.cwiseMax(p);
  }
  // In double precision a shape far from the origin keeps about 16 - log10(offset / size) digits.
  const double extent = (high - low).norm();
  if (extent > 0 && largest / extent > 1e8)
    raw.warnings.push_back(
        fmt::format("the mesh lies {:.3g} from the origin, {:.2g} times its size: its shape keeps "
                    "only about {:.0f} significant digits; translate it towards the origin",
                    largest, largest / extent, std::max(0.0, 16 - std::log10(largest / extent))));

  // Degenerate (zero-area) faces: a few are tolerated, a mesh of nothing else is not.
  double total = 0.0;
  std::vector<double> areas(raw.faces.size());
  for (size_t f = 0; f < raw.faces.size(); ++f) {
    const Face& t = raw.faces[f];
    areas[f] = triangle_area(raw.positions[t[0]], raw.positions[t[1]], raw.positions[t[2]]);
    total += areas[f];
  }
  if (!(total > 0.0)) throw MeshError(path, "every face has zero area (all faces are degenerate)");
  const double tiny = 1e-12 * total / static_cast<double>(raw.faces.size());
  long long degenerate = std::count_if(areas.begin(), areas.end(), [&](double a) { return a <= tiny; });
  if (degenerate * 2 > static_cast<long long>(raw.faces.size()))
    throw MeshError(path, fmt::format("{} of {} faces have zero area (degenerate mesh)", degenerate, raw.faces.size()));
  if (degenerate > 0) raw.warnings.push_back(fmt::format("{} faces have zero area", degenerate));
  return raw;
}

Topology analyze(const Surface& s) {
  Topology t;
  const int nv = s.n_vertices();
  // Components by union-find over face vertices.
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Face& f : s.faces)
    for (int k = 1; k < 3; ++k) parent[find(f[k])] = find(f[0]);
  std::vector<bool> used(nv, false);
  for (const Face& f : s.faces)
    for (int v : f) used[v] = true;
  for (int v = 0; v < nv; ++v) {
    if (!used[v])
      ++t.isolated_vertices;
    else if (find(v) == v)
      ++t.components;
  }

  // Edge uses: how many faces have each undirected edge and how they traverse it.
  const edge_faces::Table table = edge_faces::build(s.faces, nv);
  std::vector<std::pair<int, int>> boundary;
  for (int e = 0; e < table.n_edges(); ++e) {
    const int uses = table.uses(e);
    int forward = 0;
    for (int i = table.offsets[e]; i < table.offsets[e + 1]; ++i) forward += table.forward[i];
    if (uses == 1) boundary.push_back(table.edges[e]);
    if (uses > 2) ++t.nonmanifold_edges;
    if (uses == 2 && forward != 1) ++t.inconsistent_edges;
  }
  t.boundary_edges = static_cast<int>(boundary.size());
  // Boundary loops: components of the boundary-edge graph.
  std::vector<int> bparent(nv);
  std::iota(bparent.begin(), bparent.end(), 0);
  auto bfind = [&](int x) {
    while (bparent[x] != x) x = bparent[x] = bparent[bparent[x]];
    return x;
  };
  std::vector<bool> on_boundary(nv, false);
  for (const auto& [a, b] : boundary) {
    on_boundary[a] = on_boundary[b] = true;
    bparent[bfind(a)] = bfind(b);
  }
  for (int v = 0; v < nv; ++v)
    if (on_boundary[v] && bfind(v) == v) ++t.boundary_loops;
  return t;
}

int orient_consistently(std::vector<Face>& faces) {
  const int nf = static_cast<int>(faces.size());
  // Faces around each undirected edge (a flip below turns a face, it keeps its edges).
  const edge_faces::Table table = edge_faces::build(faces);
  auto has_directed = [&](int f, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (faces[f][k] == a && faces[f][(k + 1) % 3] == b) return true;
    return false;
  };
  std::vector<char> seen(nf, 0);
  std::vector<int> queue;
  int flipped = 0;
  for (int seed = 0; seed < nf; ++seed) {
    if (seen[seed]) continue;
    seen[seed] = 1;
    queue.assign(1, seed);
    for (size_t q = 0; q < queue.size(); ++q) {
      int f = queue[q];
      for (int k = 0; k < 3; ++k) {
        int a = faces[f][k], b = faces[f][(k + 1) % 3];
        const int e = table.find(a, b);
        if (e < 0 || table.uses(e) != 2) continue;  // only manifold edges say how a neighbour should turn
        const int* around = table.face.data() + table.offsets[e];
        int g = around[0] == f ? around[1] : around[0];
        if (seen[g]) continue;
        seen[g] = 1;
        if (has_directed(g, a, b)) {  // same direction as f: g is flipped relative to f
          std::swap(faces[g][1], faces[g][2]);
          ++flipped;
        }
        queue.push_back(g);
      }
    }
  }
  return flipped;
}

}  // namespace isoring::mesh_io
