// The node types isoring ships, and the one place that registers them (nodes/builtin.cpp): read it as
// the table of contents of the node set.
#pragma once

#include "engine/registry.h"

namespace isoring::nodes {

// Adds every built-in node type to `registry`; throws std::logic_error if one is there already.
void register_builtin_nodes(engine::Registry& registry);

// Each built-in type's definition, in the file of the same name.
engine::NodeType load_node_type();
engine::NodeType decimate_node_type();
engine::NodeType perturb_node_type();
engine::NodeType cut_holes_node_type();
engine::NodeType geodesic_node_type();
engine::NodeType descriptor_node_type();
engine::NodeType nms_node_type();
engine::NodeType affinity_node_type();
engine::NodeType spectral_node_type();
engine::NodeType discretize_node_type();
engine::NodeType refine_node_type();
engine::NodeType alternatives_node_type();
engine::NodeType join_node_type();
engine::NodeType laplacian_node_type();
engine::NodeType zoomout_node_type();
engine::NodeType landmarks_node_type();
engine::NodeType error_node_type();
engine::NodeType export_correspondences_node_type();
engine::NodeType export_dense_map_node_type();
engine::NodeType export_features_node_type();
engine::NodeType picture_descriptor_node_type();
engine::NodeType picture_matches_node_type();

}  // namespace isoring::nodes
