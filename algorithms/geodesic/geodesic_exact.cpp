// Exact polyhedral geodesics (Mitchell-Mount-Papadimitriou as implemented by CGAL's
// Surface_mesh_shortest_path). Compiled only when CGAL is found; CGAL's package is GPL.
#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/io/mesh_io.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <stdexcept>

namespace isoring::geodesic {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using TriangleMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Traits = CGAL::Surface_mesh_shortest_path_traits<Kernel, TriangleMesh>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
using VertexIndex = TriangleMesh::Vertex_index;

class ExactOracle : public DistanceOracle {
 public:
  explicit ExactOracle(const Surface& s) : surface_(s) {
    // CGAL needs a consistently oriented manifold; orientation does not change distances.
    std::vector<Face> faces = s.faces;
    mesh_io::orient_consistently(faces);
    for (const Vec3& p : s.positions) mesh_.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
    for (const Face& f : faces) {
      auto fh = mesh_.add_face(VertexIndex(f[0]), VertexIndex(f[1]), VertexIndex(f[2]));
      if (fh == TriangleMesh::null_face())
        throw std::runtime_error("exact geodesics need an orientable manifold mesh; a face around vertex " +
                                 std::to_string(f[0]) + " could not be added (use method fmm)");
    }
  }

  std::vector<double> from(std::span<const int> sources) const override {
    ShortestPath paths(mesh_);
    for (int v : sources) paths.add_source_point(VertexIndex(v));
    paths.build_sequence_tree();
    std::vector<double> d(mesh_.number_of_vertices(), kInf);
    for (auto v : mesh_.vertices()) {
      if (mesh_.is_isolated(v)) continue;
      d[v.idx()] = paths.shortest_distance_to_source_points(v).first;
    }
    return d;
  }

  void ball(int center, double radius, std::vector<Reached>& out) const override {
    const int src[1] = {center};
    std::vector<double> d = from(src);
    std::vector<char> seen(d.size(), 0);
    ball_from_field(surface_, d, radius, out, seen);
  }

  Method method() const override { return Method::exact; }

 private:
  const Surface& surface_;
  TriangleMesh mesh_;
};

}  // namespace

std::unique_ptr<DistanceOracle> make_exact_oracle(const Surface& surface) {
  return std::make_unique<ExactOracle>(surface);
}
bool exact_available() { return true; }

}  // namespace isoring::geodesic
