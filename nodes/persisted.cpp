#include "nodes/persisted.h"

#include "algorithms/io/mesh_io.h"
#include "engine/binary_io.h"

#include <fmt/format.h>

#include <stdexcept>

namespace isoring::nodes::persisted {

namespace binary = engine::binary;

namespace {

constexpr std::uint64_t kMaxString = 1 << 20;

void write_matrix(std::ostream& out, const Eigen::MatrixXd& m) {
  binary::write<std::int64_t>(out, m.rows());
  binary::write<std::int64_t>(out, m.cols());
  out.write(reinterpret_cast<const char*>(m.data()), static_cast<std::streamsize>(m.size() * sizeof(double)));
}

// `rows` and `cols`: the shape the upstream values imply (-1: any up to `max_rows`).
Eigen::MatrixXd read_matrix(std::istream& in, std::int64_t rows, std::int64_t cols, std::int64_t max_rows,
                            const char* what) {
  const auto r = binary::read<std::int64_t>(in), c = binary::read<std::int64_t>(in);
  const bool fits =
      r >= 0 && c >= 0 && r <= max_rows && c <= max_rows && (rows < 0 || r == rows) && (cols < 0 || c == cols);
  if (!fits) throw std::runtime_error(fmt::format("its {} are {} x {}, which the inputs do not give", what, r, c));
  Eigen::MatrixXd m(r, c);
  if (!in.read(reinterpret_cast<char*>(m.data()), static_cast<std::streamsize>(m.size() * sizeof(double))))
    throw std::runtime_error("truncated cache entry");
  return m;
}

void check_vertices(const std::vector<int>& vertices, int n, const char* what) {
  for (int v : vertices)
    if (v < 0 || v >= n) throw std::runtime_error(fmt::format("{} names vertex {} of a mesh of {}", what, v, n));
}

}  // namespace

void write_decimated(std::ostream& out, const Mesh& mesh) {
  const Surface& s = mesh.surface;
  std::vector<double> xyz;
  xyz.reserve(3 * s.positions.size());
  for (const Vec3& p : s.positions) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  binary::write_vector(out, xyz);
  binary::write_vector(out, s.faces);
  binary::write_vector(out, mesh.original_index);
}

std::shared_ptr<const Mesh> read_decimated(std::istream& in, const std::shared_ptr<const Mesh>& input) {
  const Surface& original = input->original_surface ? *input->original_surface : input->surface;
  const auto n_input = static_cast<std::uint64_t>(input->surface.n_vertices());
  const auto xyz = binary::read_vector<double>(in, 3 * n_input);
  if (xyz.size() % 3 != 0) throw std::runtime_error("its positions are not triples");
  if (xyz.size() == 3 * n_input) return input;  // nothing was removed: decimate passed its input on
  std::vector<Vec3> positions(xyz.size() / 3);
  for (size_t v = 0; v < positions.size(); ++v) positions[v] = Vec3(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
  auto faces = binary::read_vector<Face>(in, 2 * n_input + 8);
  auto original_index = binary::read_vector<int>(in, n_input);
  if (original_index.size() != positions.size())
    throw std::runtime_error(
        fmt::format("it maps {} of its {} vertices to the file", original_index.size(), positions.size()));
  check_vertices(original_index, original.n_vertices(), "its map to the file");
  for (const Face& f : faces)
    for (int v : f)
      if (v < 0 || v >= static_cast<int>(positions.size()))
        throw std::runtime_error("a face names a vertex out of range");
  auto mesh = std::make_shared<Mesh>();
  mesh->name = input->name;
  mesh->path = input->path;
  mesh->surface = Surface::build(std::move(positions), std::move(faces));
  mesh->original_index = std::move(original_index);
  // As decimate_mesh does: the input's original surface, or the input's own (shared, not copied).
  mesh->original_surface =
      input->original_surface ? input->original_surface : std::shared_ptr<const Surface>(input, &input->surface);
  const mesh_io::Topology topo = mesh_io::analyze(mesh->surface);
  mesh->components = topo.components;
  mesh->boundary_loops = topo.boundary_loops;
  mesh->inconsistent_edges = topo.inconsistent_edges;
  return mesh;
}

void write_descriptor(std::ostream& out, const Descriptor& d) {
  binary::write_vector(out, d.radii);
  binary::write_string(out, d.spacing);
  binary::write_string(out, d.area);
  write_matrix(out, d.scores);
}

std::shared_ptr<const Descriptor> read_descriptor(std::istream& in, const std::shared_ptr<const Geodesics>& geodesics) {
  auto d = std::make_shared<Descriptor>();
  d->geodesics = geodesics;
  d->radii = binary::read_vector<double>(in, 64);
  d->spacing = binary::read_string(in, kMaxString);
  d->area = binary::read_string(in, kMaxString);
  const int rows = geodesics->balls.rows();
  d->scores = read_matrix(in, rows, static_cast<std::int64_t>(d->radii.size()), std::max(rows, 64), "scores");
  return d;
}

void write_features(std::ostream& out, const Features& f) {
  binary::write_vector(out, f.vertices);
  write_matrix(out, f.scores);
}

std::shared_ptr<const Features> read_features(std::istream& in, const std::shared_ptr<const Descriptor>& descriptor) {
  auto f = std::make_shared<Features>();
  f->descriptor = descriptor;
  const int n = descriptor->geodesics->n();
  f->vertices = binary::read_vector<int>(in, static_cast<std::uint64_t>(n));
  check_vertices(f->vertices, n, "a feature");
  f->scores = read_matrix(in, static_cast<std::int64_t>(f->vertices.size()), descriptor->scores.cols(), std::max(n, 64),
                          "feature scores");
  return f;
}

void write_affinity(std::ostream& out, const Affinity& a) {
  binary::write_vector(out, a.candidates);
  Eigen::SparseMatrix<double> m = a.matrix;
  m.makeCompressed();
  binary::write<std::int64_t>(out, m.rows());
  binary::write_vector(out, std::vector<int>(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1));
  binary::write_vector(out, std::vector<int>(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros()));
  binary::write_vector(out, std::vector<double>(m.valuePtr(), m.valuePtr() + m.nonZeros()));
  binary::write_string(out, a.order);
  write_matrix(out, a.source_distances);
  write_matrix(out, a.target_distances);
}

std::shared_ptr<const Affinity> read_affinity(std::istream& in, const std::shared_ptr<const Features>& source,
                                              const std::shared_ptr<const Features>& target) {
  auto a = std::make_shared<Affinity>();
  a->source = source;
  a->target = target;
  const auto ns = static_cast<int>(source->vertices.size()), nt = static_cast<int>(target->vertices.size());
  const auto max_candidates = static_cast<std::uint64_t>(ns) * static_cast<std::uint64_t>(nt);
  a->candidates = binary::read_vector<Candidate>(in, max_candidates);
  for (const auto& c : a->candidates)
    if (c.source < 0 || c.source >= ns || c.target < 0 || c.target >= nt)
      throw std::runtime_error("a candidate names a feature out of range");
  const auto size = static_cast<std::int64_t>(a->candidates.size());
  if (binary::read<std::int64_t>(in) != size) throw std::runtime_error("its matrix is not candidates x candidates");
  const auto outer = binary::read_vector<int>(in, static_cast<std::uint64_t>(size) + 1);
  const auto inner = binary::read_vector<int>(in, static_cast<std::uint64_t>(size) * static_cast<std::uint64_t>(size));
  const auto values = binary::read_vector<double>(in, inner.size());
  // A compressed column-major matrix: outer starts at 0, never decreases, ends at the nonzero count, and
  // every inner index is a row.
  bool consistent = static_cast<std::int64_t>(outer.size()) == size + 1 && outer.front() == 0 &&
                    outer.back() == static_cast<int>(inner.size()) && values.size() == inner.size();
  for (size_t k = 1; consistent && k < outer.size(); ++k) consistent = outer[k] >= outer[k - 1];
  for (size_t k = 0; consistent && k < inner.size(); ++k) consistent = inner[k] >= 0 && inner[k] < size;
  if (!consistent) throw std::runtime_error("its sparse matrix is inconsistent");
  a->matrix = Eigen::Map<const Eigen::SparseMatrix<double>>(size, size, static_cast<Eigen::Index>(values.size()),
                                                            outer.data(), inner.data(), values.data());
  a->order = binary::read_string(in, kMaxString);
  const bool distances = a->order != "first";
  a->source_distances = read_matrix(in, distances ? ns : 0, distances ? ns : 0, ns, "source distances");
  a->target_distances = read_matrix(in, distances ? nt : 0, distances ? nt : 0, nt, "target distances");
  return a;
}

void write_scores(std::ostream& out, const Scores& s) {
  binary::write_vector(out, std::vector<double>(s.vector.data(), s.vector.data() + s.vector.size()));
  binary::write(out, s.eigenvalue);
  binary::write(out, s.iterations);
  binary::write(out, s.residual);
}

std::shared_ptr<const Scores> read_scores(std::istream& in, const std::shared_ptr<const Affinity>& affinity) {
  auto s = std::make_shared<Scores>();
  s->affinity = affinity;
  const auto vector = binary::read_vector<double>(in, affinity->candidates.size());
  if (vector.size() != affinity->candidates.size())
    throw std::runtime_error(
        fmt::format("it scores {} candidates, the affinity has {}", vector.size(), affinity->candidates.size()));
  s->vector = Eigen::Map<const Eigen::VectorXd>(vector.data(), static_cast<Eigen::Index>(vector.size()));
  s->eigenvalue = binary::read<double>(in);
  s->iterations = binary::read<int>(in);
  s->residual = binary::read<double>(in);
  return s;
}

void write_correspondences(std::ostream& out, const Correspondences& c) {
  binary::write_vector(out, c.matches);
  binary::write_vector(out, c.group);
}

std::shared_ptr<const Correspondences> read_correspondences(std::istream& in, const std::shared_ptr<const Mesh>& source,
                                                            const std::shared_ptr<const Mesh>& target) {
  auto c = std::make_shared<Correspondences>();
  c->source = source;
  c->target = target;
  const int ns = source->surface.n_vertices(), nt = target->surface.n_vertices();
  // A map may hold several hypotheses of up to one match per source vertex each.
  const auto max_matches = 64 * static_cast<std::uint64_t>(ns);
  c->matches = binary::read_vector<Match>(in, max_matches);
  for (const Match& m : c->matches)
    if (m.source_vertex < 0 || m.source_vertex >= ns || m.target_vertex < 0 || m.target_vertex >= nt)
      throw std::runtime_error("a match names a vertex out of range");
  c->group = binary::read_vector<int>(in, max_matches);
  if (!c->group.empty() && c->group.size() != c->matches.size())
    throw std::runtime_error(fmt::format("it labels {} of {} matches", c->group.size(), c->matches.size()));
  return c;
}

void write_metrics(std::ostream& out, const Metrics& m) {
  binary::write_string(out, m.values.dump());
  binary::write_vector(out, m.errors);
}

std::shared_ptr<const Metrics> read_metrics(std::istream& in) {
  auto m = std::make_shared<Metrics>();
  m->values = nlohmann::json::parse(binary::read_string(in, 64 * kMaxString));
  m->errors = binary::read_vector<double>(in, 1ull << 32);
  return m;
}

}  // namespace isoring::nodes::persisted
