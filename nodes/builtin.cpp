#include "nodes/builtin.h"

namespace isoring::nodes {

void register_builtin_nodes(engine::Registry& registry) {
  // Meshes in.
  registry.add(load_node_type());
  registry.add(decimate_node_type());
  registry.add(perturb_node_type());
  registry.add(cut_holes_node_type());
  // The thesis's method: geodesic vicinities, the vicinity area descriptor, its local maxima, the
  // double-order affinity among them, its leading eigenvector, and one-to-one matches from it.
  registry.add(geodesic_node_type());
  registry.add(descriptor_node_type());
  registry.add(nms_node_type());
  registry.add(affinity_node_type());
  registry.add(spectral_node_type());
  registry.add(discretize_node_type());
  // From sparse matches to a dense map: placing more points, then ZoomOut in the Laplace-Beltrami basis.
  registry.add(refine_node_type());
  registry.add(alternatives_node_type());
  registry.add(join_node_type());
  registry.add(laplacian_node_type());
  registry.add(zoomout_node_type());
  // Scoring against ground truth.
  registry.add(landmarks_node_type());
  registry.add(error_node_type());
  // Files and pictures out.
  registry.add(export_correspondences_node_type());
  registry.add(export_dense_map_node_type());
  registry.add(export_features_node_type());
  registry.add(picture_descriptor_node_type());
  registry.add(picture_matches_node_type());
}

namespace {
// The global registry holds the built-in set from the moment the library is loaded, so the command
// line, the library's default arguments and the tests find it without a call.
const bool registered = (register_builtin_nodes(engine::Registry::global()), true);
}  // namespace

}  // namespace isoring::nodes
