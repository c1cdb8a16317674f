// Mesh loading: files that work keep every vertex in order; broken files are refused with the file
// and the problem named.
#include "algorithms/io/mesh_io.h"
#include "algorithms/geometry/edge_faces.h"
#include "node_runner.h"
#include "process.h"

#include <doctest/doctest.h>

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

using namespace isoring;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir() {
  fs::path d = fs::temp_directory_path() / "isoring-test-meshes";
  fs::create_directories(d);
  return d;
}

fs::path write(const std::string& name, const std::string& contents) {
  fs::path p = scratch_dir() / name;
  std::ofstream(p, std::ios::binary) << contents;
  return p;
}

// The loader's message for a file, or "" when it loads.
std::string refusal(const fs::path& p) {
  try {
    mesh_io::read_mesh(p.string());
  } catch (const mesh_io::MeshError& e) {
    return e.what();
  }
  return "";
}

const char* kTetra = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

}  // namespace

TEST_CASE("a good OFF keeps its vertices, order and faces") {
  auto raw = mesh_io::read_mesh(write("tetra.off", kTetra).string());
  REQUIRE(raw.positions.size() == 4);
  CHECK(raw.faces.size() == 4);
  CHECK(raw.positions[3] == Vec3(0, 0, 1));
  CHECK(raw.faces[0] == Face{0, 2, 1});
}

TEST_CASE("OBJ and PLY load, polygons are fan-triangulated") {
  auto obj = mesh_io::read_mesh(write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").string());
  CHECK(obj.positions.size() == 4);
  CHECK(obj.faces.size() == 2);
  auto ply = mesh_io::read_mesh(write("tri.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
                                    .string());
  CHECK(ply.positions.size() == 3);
  CHECK(ply.faces.size() == 1);
}

TEST_CASE("broken files are refused with the file and the problem") {
  struct Case {
    const char* name;
    std::string contents;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"empty.off", "", "the file is empty"},
      {"header_only.off", "OFF\n", "no vertex and face counts"},
      {"counts_lie_more.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "truncated, or the counts are wrong"},
      {"counts_lie_less.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n", "holds more lines"},
      {"huge.off", "OFF\n900000000 900000000 0\n0 0 0\n", "more than the limit"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "not finite"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "not finite"},
      {"index_range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "uses vertex index 7"},
      {"index_negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "uses vertex index -1"},
      {"text.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "\"zero\" is not a number"},
      {"repeated.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n", "twice"},
      {"degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", "zero area"},
      {"no_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces"},
      {"garbage.off", "\x7f\x45\x4c\x46 garbage", "not an OFF file"},
      {"mesh.stl", "solid x\n", "unknown mesh format \".stl\""},
      {"bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "vertex index"},
      // Found by fuzzing: OpenMesh's PLY reader looped forever on these headers.
      {"garbled_header.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
       "property float z&element face 2\nproperty list uchar vertex_indices\nend_header\n0 0 0\n",
       "PLY header line 6"},
      {"list_without_type.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "PLY header line 8"},
      // Found by fuzzing: OpenMesh's OBJ reader aborted the process on this face.
      {"slashes.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf /&/1 2/1 3\n", "line 4"},
      {"bad_corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/x 3\n", "is not a face corner"},
      // Found by fuzzing: OpenMesh's ASCII PLY reader looped on a garbled number.
      {"garbled_number.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0\x83 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "line 10: \"0\\x83\" is not a number"},
      {"bad_version.ply", "ply\nformat ascii \xc7.0\nelement vertex 3\nend_header\n", "PLY header line 2"},
      {"huge_corner_count.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n9223372036854775807 0 1 2\n", "face 0 should list"},
      {"unknown_keyword.ply", "ply\nformat ascii 1.0\nelement vertex 3\nbogus line\nend_header\n",
       "not a PLY header keyword"},
      {"truncated.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
       "property float z\nelement face 50\nproperty list uchar int vertex_indices\nend_header\n\x01\x02",
       "truncated"},
  };
  for (const auto& c : cases) {
    const fs::path p = write(c.name, c.contents);
    const std::string e = refusal(p);
    CHECK_MESSAGE(e.find(p.string() + ": ") == 0, (std::string(c.name) + ": " + e));
    CHECK_MESSAGE(e.find(c.expected) != std::string::npos, (std::string(c.name) + ": " + e));
  }
  CHECK(refusal(scratch_dir() / "missing.off").find("no such file") != std::string::npos);
  CHECK(refusal(scratch_dir()).find("is a directory") != std::string::npos);
}

TEST_CASE("edge table: each undirected edge's faces, in the order a map keyed by the edge gives") {
  // A fan with a boundary, an edge shared by three faces, a face listed twice and one turned the other way.
  const std::vector<Face> faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {2, 1, 5}, {1, 2, 6},
                                   {0, 2, 3}, {3, 2, 0}, {7, 4, 3}, {4, 7, 8}};
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> expected;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      expected[{std::min(a, b), std::max(a, b)}].push_back({f, a < b});
    }
  for (int n_vertices : {0, 9, 20}) {
    const edge_faces::Table t = edge_faces::build(faces, n_vertices);
    REQUIRE(t.n_edges() == static_cast<int>(expected.size()));
    int e = 0;
    for (const auto& [edge, uses] : expected) {
      CHECK(t.edges[e] == edge);
      REQUIRE(t.uses(e) == static_cast<int>(uses.size()));
      for (int i = 0; i < t.uses(e); ++i) {
        CHECK(t.face[t.offsets[e] + i] == uses[i].first);
        CHECK(static_cast<bool>(t.forward[t.offsets[e] + i]) == uses[i].second);
      }
      CHECK(t.find(edge.first, edge.second) == e);
      CHECK(t.find(edge.second, edge.first) == e);
      ++e;
    }
    CHECK(t.find(5, 8) == -1);
    CHECK(t.find(0, 100) == -1);
  }
}

TEST_CASE("topology: components, boundaries and orientation are counted") {
  auto raw = mesh_io::read_mesh(write("tetra2.off", kTetra).string());
  Surface s = Surface::build(raw.positions, raw.faces);
  auto t = mesh_io::analyze(s);
  CHECK(t.components == 1);
  CHECK(t.boundary_loops == 0);
  CHECK(t.inconsistent_edges == 0);
  std::vector<Face> flipped = raw.faces;
  std::swap(flipped[1][1], flipped[1][2]);
  CHECK(mesh_io::analyze(Surface::build(raw.positions, flipped)).inconsistent_edges == 3);
  CHECK(mesh_io::orient_consistently(flipped) == 1);
  CHECK(mesh_io::analyze(Surface::build(raw.positions, flipped)).inconsistent_edges == 0);
}

TEST_CASE("every mesh in ../shared/data loads with the file's vertex count") {
  const fs::path data = testing::shared_data();
  if (data.empty()) {
    MESSAGE("skipped: ../shared/data is not beside the repository");
    return;
  }
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(data)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".off" && ext != ".ply") continue;
    // The vertex count the header announces.
    std::ifstream in(entry.path());
    std::string line;
    long long announced = -1;
    if (ext == ".off") {
      std::getline(in, line);
      in >> announced;
    } else {
      while (std::getline(in, line) && line.rfind("end_header", 0) != 0)
        if (line.rfind("element vertex ", 0) == 0) announced = std::stoll(line.substr(15));
    }
    auto raw = mesh_io::read_mesh(entry.path().string());
    CHECK_MESSAGE(static_cast<long long>(raw.positions.size()) == announced, entry.path().string());
    ++checked;
  }
  CHECK(checked >= 50);
}

TEST_CASE("loads from several threads at once agree (OpenMesh's readers keep state)") {
  // The source and target branches load at the same time; a race in the reader once turned a PLY's
  // faces into empty ones.
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 400\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 722\nproperty list uchar int vertex_indices\nend_header\n";
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i)
      ply += std::to_string(i) + " " + std::to_string(j) + " " + std::to_string((i * j) % 3) + "\n";
  for (int j = 0; j + 1 < 20; ++j)
    for (int i = 0; i + 1 < 20; ++i) {
      int a = j * 20 + i, b = a + 1, c = a + 20, d = c + 1;
      ply += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) + "\n";
      ply += "3 " + std::to_string(a) + " " + std::to_string(d) + " " + std::to_string(c) + "\n";
    }
  const fs::path p = write("threads.ply", ply);
  const auto reference = mesh_io::read_mesh(p.string());
  std::vector<std::thread> threads;
  std::atomic<int> mismatches{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (int k = 0; k < 10; ++k) {
        try {
          auto raw = mesh_io::read_mesh(p.string());
          if (raw.faces != reference.faces || raw.positions != reference.positions) ++mismatches;
        } catch (const std::exception&) {
          ++mismatches;
        }
      }
    });
  for (auto& t : threads) t.join();
  CHECK(mismatches == 0);
}

TEST_CASE("the broken-input corpus: every file loads with its expected area or is refused for its named reason") {
  // Each file of tests/fuzz/corpus/mesh (the mesh fuzzer's seeds: the first byte picks OFF, PLY or OBJ,
  // as in fuzz_mesh_loader.cpp) with what must come of it: an area when it loads, or a piece of the
  // refusal. A file added there without an entry here fails the test.
  struct Expected {
    double area;          // when it loads
    std::string refusal;  // when it must not
  };
  const double octahedron = 4 * std::sqrt(3.0);
  const std::map<std::string, Expected> expected = {
      {"quad.off", {1.0, ""}},
      {"tetra.off", {0, ""}},
      {"quad.obj", {1.0, ""}},
      {"tetra.obj", {0, ""}},
      {"square.ply", {0, ""}},
      {"tri.ply", {0, ""}},
      // OFF variants, read by their header.
      {"noff_no_normals.off", {0, "line 3: vertex 0 has 3 numbers, but each NOFF vertex is x y z nx ny nz"}},
      {"coff.off", {octahedron, ""}},
      {"cnoff.off", {octahedron, ""}},
      {"stoff.off", {octahedron, ""}},
      {"4off.off", {octahedron / 4, ""}},  // every w is 2: the octahedron at half size
      {"ndim3.off", {octahedron, ""}},
      {"ndim4.off", {0, "a 4-dimensional nOFF file is not a surface in 3D space"}},
      {"noff_binary.off", {0, "binary OFF variants"}},
      // OFF BINARY as OpenMesh writes it (little-endian): a tetrahedron with edges 1, 1, 1 at one corner.
      {"openmesh_binary_tet.off", {1.5 + std::sqrt(3.0) / 2, ""}},
      // Text where the binary counts are: 1,179,602,432 vertices and a negative face count (OpenMesh's
      // reader hung on it; found by fuzzing).
      {"binary_counts_from_text.off", {0, "are negative"}},
      {"binary_huge_face.off", {0, "inside face 0's 2147483647 indices"}},
      {"coff_two_colours.off", {0, "line 3: vertex 0 has 5 numbers, but each COFF vertex is x y z and a colour"}},
      {"face_two_colours.off", {0, "line 6: face 0 has 2 numbers after its 3 indices"}},
      // Comments before the counts, the vertices and the faces; face colours; the counts on the OFF line.
      {"comments_colours.off", {octahedron, ""}},
      {"oneline.off", {octahedron, ""}},
      // Coordinates: double precision, and a clear word past the range.
      {"far_double.ply", {0.5, ""}},
      {"beyond_float.off", {0, "line 4: vertex 1 has a coordinate of magnitude 1e+39, beyond the 1e+30"}},
      {"big.obj", {0, "line 2 (\"v 1e39 0 0\"): a coordinate of magnitude 1e+39"}},
      // A texture-coordinate list on faces; a missing material file (OpenMesh's message becomes a warning).
      {"tex.ply", {0.5, ""}},
      // OpenMesh's reader lost its place on these (the second face came out empty), and narrowed doubles.
      {"texcoord_first.ply", {1.0, ""}},
      {"texcoord_two_faces.ply", {1.0, ""}},
      {"texcoord_binary.ply", {1.0, ""}},
      {"double_binary.ply", {1.0, ""}},  // at 1e7 from the origin: float would give an area of 2
      {"mtl.obj", {0.5, ""}},
  };
  const fs::path corpus = testing::source_dir() / "tests" / "fuzz" / "corpus" / "mesh";
  int seen = 0;
  for (const auto& entry : fs::directory_iterator(corpus)) {
    const std::string name = entry.path().filename().string();
    CAPTURE(name);
    auto it = expected.find(name);
    REQUIRE_MESSAGE(it != expected.end(), "a corpus file without an expectation");
    ++seen;
    const std::string bytes = testing::read_text(entry.path());
    REQUIRE(!bytes.empty());
    static const char* kExtensions[] = {".off", ".ply", ".obj"};
    const fs::path file =
        write("corpus-" + entry.path().stem().string() + kExtensions[static_cast<unsigned char>(bytes[0]) % 3],
              bytes.substr(1));
    const std::string refused = refusal(file);
    if (!it->second.refusal.empty()) {
      CHECK(refused.find(file.string() + ": ") == 0);
      CHECK_MESSAGE(refused.find(it->second.refusal) != std::string::npos, refused);
      continue;
    }
    REQUIRE_MESSAGE(refused.empty(), refused);
    auto raw = mesh_io::read_mesh(file.string());
    if (it->second.area > 0)
      CHECK(Surface::build(raw.positions, raw.faces).area == doctest::Approx(it->second.area).epsilon(1e-12));
  }
  CHECK(seen == static_cast<int>(expected.size()));
}

TEST_CASE("OpenMesh's own messages become the mesh's warnings instead of going to stderr") {
  const fs::path p = write("material.obj", "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const auto raw = mesh_io::read_mesh(p.string());
  bool named = false;
  for (const auto& w : raw.warnings) named |= w.find("OpenMesh: ") == 0 && w.find("nowhere.mtl") != std::string::npos;
  CHECK(named);
}

TEST_CASE("coordinates stay in double precision: a shape far from the origin keeps its area") {
  std::string off = "OFF\n4 4 0\n";
  for (const char* v : {"0 0 0", "1 0 0", "0 1 0", "0 0 1"}) {
    std::istringstream in(v);
    double x, y, z;
    in >> x >> y >> z;
    off += fmt::format("{:.17g} {:.17g} {:.17g}\n", x + 1e7, y + 1e7, z + 1e7);
  }
  off += "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const auto near = mesh_io::read_mesh(write("tetra_near.off", kTetra).string());
  const auto far = mesh_io::read_mesh(write("tetra_far.off", off).string());
  CHECK(Surface::build(far.positions, far.faces).area ==
        doctest::Approx(Surface::build(near.positions, near.faces).area).epsilon(1e-9));
  CHECK(far.warnings.empty());
  // At 1e12 times its size the shape keeps few digits: said, not hidden.
  std::string farther = "OFF\n3 1 0\n1e12 1e12 1e12\n1000000000001 1e12 1e12\n1e12 1000000000001 1e12\n3 0 1 2\n";
  const auto lost = mesh_io::read_mesh(write("tri_farther.off", farther).string());
  REQUIRE(!lost.warnings.empty());
  CHECK(lost.warnings.back().find("significant digits") != std::string::npos);
}
