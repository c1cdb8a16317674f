#include "algorithms/matching/map_distortion.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace isoring::map_distortion {

namespace {

// The diffusion time is one over this function's eigenvalue (each shape's own, so that a shape and an
// isometric copy weigh alike): the first 20 or so functions carry the distance, the higher ones, where
// two shapes' bases agree least, fade out. Against the biharmonic distance (1 / lambda^2, dominated by
// the lowest functions, which a hole or a near cut changes most) it kept the gains on the clean tosca5k
// pairs and lost fewer pairs with a hole (docs/results.md); 1 / lambda_10 did about the same.
constexpr int kTimeFunction = 20;

// The weights exp(-t lambda_j), t = 1 / lambda_(kTimeFunction), of functions 1 .. k-1: Euclidean
// distance between rows of phi so weighted is the diffusion distance at time t in k functions.
// Functions of eigenvalue ~0 (constant on a piece of a shape in several) carry no distance: weight 0.
Eigen::RowVectorXd diffusion_weights(const Eigen::MatrixXd& phi, const Eigen::VectorXd& lambda, int k,
                                     const char* side) {
  if (phi.cols() < k || lambda.size() < k)
    throw std::invalid_argument(std::string("map_distortion: the ") + side + " basis has fewer than " +
                                std::to_string(k) + " functions");
  const double scale = lambda[std::min(k - 1, kTimeFunction)];
  Eigen::RowVectorXd weights = Eigen::RowVectorXd::Zero(k - 1);
  if (!(scale > 0)) return weights;
  for (int j = 1; j < k; ++j)
    if (lambda[j] > 1e-9 * std::max(1.0, lambda[k - 1])) weights[j - 1] = std::exp(-lambda[j] / scale);
  return weights;
}

}  // namespace

Distortion::Distortion(const Eigen::MatrixXd& phi_s, const Eigen::VectorXd& lambda_s, const Eigen::MatrixXd& phi_t,
                       const Eigen::VectorXd& lambda_t, const std::vector<int>& samples, int k, int pairs,
                       unsigned seed) {
  if (k < 2) throw std::invalid_argument("map_distortion: at least two functions are needed");
  if (samples.size() < 2) throw std::invalid_argument("map_distortion: at least two samples are needed");
  if (pairs < 1) throw std::invalid_argument("map_distortion: at least one pair is needed");
  const Eigen::RowVectorXd source_weights = diffusion_weights(phi_s, lambda_s, k, "source");
  target_weights_ = diffusion_weights(phi_t, lambda_t, k, "target");
  phi_t_ = &phi_t;
  source_rows_.resize(static_cast<Eigen::Index>(samples.size()), k - 1);
  for (size_t i = 0; i < samples.size(); ++i) {
    if (samples[i] < 0 || samples[i] >= phi_s.rows())
      throw std::invalid_argument("map_distortion: a sample is not a source vertex");
    source_rows_.row(static_cast<Eigen::Index>(i)) =
        phi_s.row(samples[i]).segment(1, k - 1).cwiseProduct(source_weights);
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> slot(0, static_cast<int>(samples.size()) - 1);
  while (static_cast<int>(pairs_.size()) < pairs) {
    const int a = slot(rng), b = slot(rng);
    if (a == b) continue;
    pairs_.push_back({a, b});
    source_distances_.push_back((source_rows_.row(a) - source_rows_.row(b)).norm());
    source_sum_ += source_distances_.back();
  }
}

double Distortion::operator()(const std::vector<int>& sample_targets) const {
  if (static_cast<Eigen::Index>(sample_targets.size()) != source_rows_.rows())
    throw std::invalid_argument("map_distortion: one target vertex per sample is needed");
  const auto k = source_rows_.cols();
  for (int t : sample_targets)
    if (t < 0 || t >= phi_t_->rows()) throw std::invalid_argument("map_distortion: a target vertex is out of range");
  // The images' rows made once: the pairs then read a small matrix.
  Eigen::MatrixXd image(source_rows_.rows(), k);
  for (Eigen::Index i = 0; i < image.rows(); ++i)
    image.row(i) = phi_t_->row(sample_targets[static_cast<size_t>(i)]).segment(1, k).cwiseProduct(target_weights_);
  double sum = 0;
  for (size_t p = 0; p < pairs_.size(); ++p) {
    const auto [a, b] = pairs_[p];
    sum += std::abs(source_distances_[p] - (image.row(a) - image.row(b)).norm());
  }
  return source_sum_ > 0 ? sum / source_sum_ : 0;
}

}  // namespace isoring::map_distortion
