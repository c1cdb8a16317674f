#include "algorithms/geometry/decimate.h"

#include "algorithms/io/mesh_io.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_set>

namespace isoring::decimate {

namespace {

// Double points: the quadrics are accumulated in double anyway, and float would blur thin features.
struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

}  // namespace

int resolve_target(int n, const Options& o) {
  if (o.target_vertices < 0)
    throw std::invalid_argument(fmt::format("target_vertices is {}; give a count of at least 4", o.target_vertices));
  long long target = o.target_vertices;
  if (target == 0) {
    if (!(o.ratio > 0.0 && o.ratio <= 1.0))
      throw std::invalid_argument(fmt::format("ratio is {}; it must be in (0, 1] when target_vertices is 0", o.ratio));
    target = std::llround(o.ratio * n);
  }
  if (target < 4)
    throw std::invalid_argument(fmt::format("target of {} vertices is below 4, the smallest closed mesh", target));
  return static_cast<int>(std::min<long long>(target, n));
}

Result decimate(const Surface& input, const Options& options) {
  const int n = input.n_vertices();
  const int target = resolve_target(n, options);
  Result result;
  if (target >= n) {
    result.surface = input;
    result.original_index.resize(n);
    std::iota(result.original_index.begin(), result.original_index.end(), 0);
    return result;
  }

  // The halfedge mesh needs agreeing neighbours; flipped faces would otherwise be refused as complex edges.
  std::vector<Face> faces = input.faces;
  mesh_io::orient_consistently(faces);

  // Quadric errors scale with length^4 and are ranked in float: normalize to unit area so that tiny or
  // huge meshes rank alike. Output positions are copied from the input, so this changes nothing else.
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : input.positions) centre += p;
  centre /= n;
  const double scale = input.area > 0 ? 1.0 / std::sqrt(input.area) : 1.0;

  TriMesh mesh;
  mesh.reserve(n, 3 * faces.size() / 2, faces.size());
  OpenMesh::VPropHandleT<int> input_index;
  mesh.add_property(input_index);
  std::vector<TriMesh::VertexHandle> handles(n);
  for (int v = 0; v < n; ++v) {
    const Vec3 p = (input.positions[v] - centre) * scale;
    handles[v] = mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
    mesh.property(input_index, handles[v]) = v;
  }
  // A directed edge already in use is a non-manifold edge; refusing it here spares OpenMesh's error
  // message per face. add_face still refuses the rarer non-manifold vertices itself.
  std::unordered_set<long long> used;
  used.reserve(faces.size() * 3);
  auto key = [n](int a, int b) { return static_cast<long long>(a) * n + b; };
  for (const Face& f : faces) {
    bool free = true;
    for (int k = 0; k < 3 && free; ++k) free = !used.count(key(f[k], f[(k + 1) % 3]));
    if (free && mesh.add_face(handles[f[0]], handles[f[1]], handles[f[2]]).is_valid()) {
      for (int k = 0; k < 3; ++k) used.insert(key(f[k], f[(k + 1) % 3]));
    } else {
      ++result.refused_faces;
    }
  }
  if (result.refused_faces * 100 > static_cast<long long>(faces.size()))
    throw std::runtime_error(fmt::format("{} of {} faces are non-manifold (more than 1%); decimation would lose them",
                                         result.refused_faces, faces.size()));

  {
    OpenMesh::Decimater::DecimaterT<TriMesh> decimater(mesh);
    OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
    decimater.add(quadric);
    decimater.module(quadric).unset_max_err();
    // Vertices stay put, so a collapse can fold a face over; folds mislead geodesics. Forbidding any face
    // to turn by 90 degrees or more in one collapse cuts folds on TOSCA cat0 -> 6000 from 83 to 24, at ~20%
    // more time. Normals are computed first, else the module computes them with a message on omerr.
    mesh.request_face_normals();
    mesh.update_face_normals();
    OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle flipping;
    decimater.add(flipping);
    decimater.module(flipping).set_max_normal_deviation(90.0);
    if (!decimater.initialize()) throw std::logic_error("OpenMesh decimater failed to initialize");
    decimater.decimate_to(static_cast<size_t>(target));
    mesh.garbage_collection();
  }

  // Garbage collection renumbers by moving the last vertices into the holes; renumber by input index
  // instead so the output keeps the input's vertex order.
  const int kept = static_cast<int>(mesh.n_vertices());
  std::vector<int> order(kept);  // order[new] = OpenMesh index
  for (int i = 0; i < kept; ++i) order[i] = i;
  auto input_of = [&](int i) { return mesh.property(input_index, TriMesh::VertexHandle(i)); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return input_of(a) < input_of(b); });
  std::vector<int> renumber(kept);
  result.original_index.resize(kept);
  std::vector<Vec3> positions(kept);
  for (int i = 0; i < kept; ++i) {
    renumber[order[i]] = i;
    result.original_index[i] = input_of(order[i]);
    positions[i] = input.positions[result.original_index[i]];
  }
  std::vector<Face> out_faces;
  out_faces.reserve(mesh.n_faces());
  for (auto fh : mesh.faces()) {
    Face f{};
    int k = 0;
    for (auto vh : mesh.fv_range(fh)) f[k++] = renumber[vh.idx()];
    out_faces.push_back(f);
  }
  mesh.remove_property(input_index);
  result.surface = Surface::build(std::move(positions), std::move(out_faces));
  return result;
}

}  // namespace isoring::decimate
