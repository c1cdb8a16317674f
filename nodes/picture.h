// What the picture nodes share: the camera params, meshes laid out side by side in camera space, and
// rendering into a PNG in the run folder.
#pragma once

#include "algorithms/render/render.h"
#include "engine/context.h"
#include "engine/contract.h"
#include "nodes/types.h"

#include <string>
#include <vector>

namespace isoring::nodes {

// draw, file, width, height, max_height, up, turn, tilt.
std::vector<engine::ParamSpec> picture_params(const std::string& default_file);

// Two meshes in the camera of the params (fitted to `first`), side by side, left to right.
struct PicturePair {
  render::MeshLayer layers[2];
  Eigen::Matrix3d rotation;
  Vec3 shift[2];
  // A vertex of mesh `side` where it is drawn.
  Vec3 at(int side, const Vec3& world) const { return rotation * world + shift[side]; }
};
PicturePair picture_pair(const Surface& first, const Surface& second, const engine::Params& params);

// The picture nodes' contract: the file name ends in .png (checked at load, even where nothing would be
// drawn, so a sweep reports it too).
std::optional<engine::ContractProblem> picture_check(const engine::ContractView& view);

// Whether to draw: not without a run folder (as in sweeps) or with `draw` off, nor (with a warning) in a
// build without pictures.
bool picture_wanted(engine::NodeContext& ctx);

// Renders at the params' size and writes the PNG; returns its name.
std::string write_picture(engine::NodeContext& ctx, const render::Scene& scene);

}  // namespace isoring::nodes
