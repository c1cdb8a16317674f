// decimate: Mesh -> a coarser Mesh whose vertices are a subset of the input's, mapped back to the file.
#pragma once

#include "algorithms/geometry/decimate.h"
#include "nodes/types.h"

#include <memory>

namespace isoring::nodes {

struct DecimatedMesh {
  std::shared_ptr<const Mesh> mesh;  // the input itself when nothing was to be removed
  int refused_faces = 0;
};

// Decimates `mesh` keeping name and path. original_index is composed with the input's own, so it
// always indexes the file; original_surface is the input's, or the input surface itself (shared, not
// copied) when the input was not decimated. Throws what decimate::decimate throws.
DecimatedMesh decimate_mesh(const std::shared_ptr<const Mesh>& mesh, const decimate::Options& options);

}  // namespace isoring::nodes
