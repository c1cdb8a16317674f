// The data types that travel on ports. Values are immutable and shared (std::shared_ptr<const T>);
// each one keeps what it was computed from, so a consumer can reach the mesh behind a descriptor.
#pragma once

#include "algorithms/matching/affinity.h"
#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/geodesic/pair_distances.h"
#include "algorithms/geometry/surface.h"
#include "engine/registry.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <nlohmann/json.hpp>
#include <oneapi/tbb/collaborative_call_once.h>

#include <map>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <string>
#include <vector>

namespace isoring {

struct Mesh {
  std::string name;  // file stem, or the procedural shape's name
  std::string path;
  Surface surface;
  // For each vertex, its index in the file it came from; empty means the identity (not decimated).
  std::vector<int> original_index;
  // The mesh as read, when this one was decimated from it (ground truth is given on it).
  std::shared_ptr<const Surface> original_surface;
  int components = 0;
  int boundary_loops = 0;
  int inconsistent_edges = 0;  // interior edges whose two faces disagree on orientation

  int file_index(int v) const { return original_index.empty() ? v : original_index[v]; }
};

// What the nodes of a sweep ask of the same geodesics again and again (feature-to-feature distances,
// error distances, the diameter), remembered beside them. Each entry is computed exactly as without
// the memo, so results do not depend on it. Thread-safe.
struct GeodesicsMemo {
  std::mutex mutex;
  std::map<std::vector<int>, Eigen::MatrixXd> among;  // cleared past kAmongEntries
  std::unordered_map<std::uint64_t, double> between;  // cleared past kBetweenEntries
  std::once_flag diameter_once;
  double diameter = 0;
  // The error nodes' landmark fields on this mesh, made once for all of them (the threads of those that
  // ask while they are made help to make them).
  tbb::collaborative_once_flag landmarks_once;
  pair_distances::Landmarks landmarks;
  static constexpr size_t kAmongEntries = 64;
  static constexpr size_t kBetweenEntries = 1 << 22;
};

struct Geodesics {
  std::shared_ptr<const Mesh> mesh;
  std::shared_ptr<const geodesic::DistanceOracle> oracle;
  geodesic::Balls balls;         // local mode: every vertex's vicinity up to balls.radius
  std::vector<float> all_pairs;  // all-pairs mode: n*n, symmetrized (D_ij + D_ji) / 2; else empty

  int n() const { return mesh->surface.n_vertices(); }
  bool has_all_pairs() const { return !all_pairs.empty(); }
  // Distances from the nearest source to every vertex.
  std::vector<double> distances_from(std::span<const int> sources) const;
  // Symmetric matrix of distances among `vertices`, each entry the mean of both directions.
  Eigen::MatrixXd among(const std::vector<int>& vertices) const;
  // The distance from a to b as the oracle measures it (early-stopping where it can).
  double between(int a, int b) const;
  // The fields from map_error::kLandmarks landmarks spread over the mesh (pair_distances.h), made at the
  // first call.
  const pair_distances::Landmarks& landmarks() const;
  // The longest geodesic, by two sweeps (farthest from vertex 0, then farthest from that): a lower
  // bound that is tight on elongated shapes, as the thesis's e_max is used.
  double diameter() const;

  std::shared_ptr<GeodesicsMemo> memo = std::make_shared<GeodesicsMemo>();
};

struct Descriptor {
  std::shared_ptr<const Geodesics> geodesics;
  std::vector<double> radii;  // absolute, ascending; the last is the base radius rho_B
  std::string spacing;        // exponential or linear
  std::string area;           // whole or partial
  Eigen::MatrixXd scores;  // one row per vicinity (geodesics->balls rows: every vertex, or the centres); column R-1 is
                           // the base ring
};

struct Features {
  std::shared_ptr<const Descriptor> descriptor;
  std::vector<int> vertices;  // by decreasing base-ring score
  Eigen::MatrixXd scores;     // #features by R: the descriptor rows of the features
};

// source and target index into the two Features.
using Candidate = affinity::Candidate;

struct Affinity {
  std::shared_ptr<const Features> source;
  std::shared_ptr<const Features> target;
  std::vector<Candidate> candidates;
  Eigen::SparseMatrix<double> matrix;  // candidates x candidates, symmetric, non-negative
  std::string order;                   // first, second or double
  Eigen::MatrixXd source_distances;    // among the source features (empty for first order only)
  Eigen::MatrixXd target_distances;    // among the target features
};

struct Scores {
  std::shared_ptr<const Affinity> affinity;
  Eigen::VectorXd vector;  // one entry per candidate, non-negative, unit norm
  double eigenvalue = 0.0;
  int iterations = 0;
  double residual = 0.0;
};

struct Match {
  int source_vertex;
  int target_vertex;
  double score;
};

struct Correspondences {
  std::shared_ptr<const Mesh> source;
  std::shared_ptr<const Mesh> target;
  std::vector<Match> matches;
  // Consensus groups (discretize's method consensus with groups > 1): group[k] is match k's, 0 the
  // preferred. A refine node tries each as its anchors; the other consumers take group 0. Empty when
  // there is a single map. A group is one-to-one; the union need not be.
  std::vector<int> group;
  bool preferred(size_t k) const { return group.empty() || group[k] == 0; }
};

// Alternative maps between the same two meshes, the first preferred: the starts a zoomout node chooses
// among. Each map is one-to-one; together they need not be.
struct Hypotheses {
  std::shared_ptr<const Mesh> source;
  std::shared_ptr<const Mesh> target;
  std::vector<std::vector<Match>> maps;
};

// A map's consensus groups as hypotheses, group 0 first (the map itself when it has none).
std::shared_ptr<const Hypotheses> hypotheses_of(const Correspondences& c);

// The first eigenfunctions of a mesh's Laplace-Beltrami operator (algorithms/spectral/laplace.h).
struct LaplaceBasis {
  std::shared_ptr<const Mesh> mesh;
  Eigen::VectorXd eigenvalues;  // ascending, for the mesh scaled to unit area
  Eigen::MatrixXd vectors;      // #V x k
};

struct Metrics {
  nlohmann::json values = nlohmann::json::object();
  std::vector<double> errors;  // per correspondence, in units of sqrt(target area)
};

}  // namespace isoring

ISORING_PORT_TYPE(isoring::Mesh, "Mesh");
ISORING_PORT_TYPE(isoring::Geodesics, "Geodesics");
ISORING_PORT_TYPE(isoring::Descriptor, "Descriptor");
ISORING_PORT_TYPE(isoring::Features, "Features");
ISORING_PORT_TYPE(isoring::Affinity, "Affinity");
ISORING_PORT_TYPE(isoring::Scores, "Scores");
ISORING_PORT_TYPE(isoring::Correspondences, "Correspondences");
ISORING_PORT_TYPE(isoring::Hypotheses, "Hypotheses");
ISORING_PORT_TYPE(isoring::LaplaceBasis, "LaplaceBasis");
ISORING_PORT_TYPE(isoring::Metrics, "Metrics");
