#include "algorithms/geometry/perturb.h"

#include "algorithms/matching/orientation.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace isoring::perturb {

namespace {

// Two independent standard normal numbers from two uniform ones (Box-Muller). u1 is in (0, 1], so the
// logarithm is finite.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(angle);
    has_spare_ = true;
    return r * std::cos(angle);
  }

 private:
  // 53 random bits as a double in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace

Result perturb(const Surface& input, const Options& options) {
  if (!(options.sigma >= 0) || !std::isfinite(options.sigma))
    throw std::invalid_argument("perturb: sigma must be a finite number >= 0");
  const double scale = options.sigma * input.mean_edge_length;
  std::vector<Vec3> positions = input.positions;
  const std::vector<Vec3> normals =
      options.direction == Direction::normal ? orientation::vertex_normals(input) : std::vector<Vec3>{};
  Gaussian gaussian(options.seed);
  double squared = 0;
  for (size_t v = 0; v < positions.size(); ++v) {
    Vec3 step;
    if (options.direction == Direction::normal) {
      step = scale * gaussian.next() * normals[v];
    } else {
      const double x = gaussian.next(), y = gaussian.next(), z = gaussian.next();
      step = scale / std::sqrt(3.0) * Vec3(x, y, z);
    }
    positions[v] += step;
    squared += step.squaredNorm();
  }
  Result r;
  if (!positions.empty() && input.mean_edge_length > 0)
    r.rms_displacement = std::sqrt(squared / static_cast<double>(positions.size())) / input.mean_edge_length;
  for (const Face& f : input.faces) {
    const Vec3 before =
        (input.positions[f[1]] - input.positions[f[0]]).cross(input.positions[f[2]] - input.positions[f[0]]);
    const Vec3 after = (positions[f[1]] - positions[f[0]]).cross(positions[f[2]] - positions[f[0]]);
    r.faces_turned += before.dot(after) < 0;
  }
  r.surface = Surface::build(std::move(positions), input.faces);
  return r;
}

}  // namespace isoring::perturb
