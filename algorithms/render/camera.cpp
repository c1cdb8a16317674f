// The camera and layout of the pictures: plain geometry, built with or without OSMesa (render.cpp).
#include "algorithms/render/render.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace isoring::render {

Eigen::Matrix3d camera_rotation(const std::vector<Vec3>& points, const Vec3& up_axis, double turn, double tilt) {
  const Vec3 up = up_axis.normalized();
  // Two horizontal axes, then the thinnest horizontal direction by a 2x2 covariance.
  Vec3 a = up.unitOrthogonal(), b = up.cross(a);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Vec3& p : points) mean += Eigen::Vector2d(p.dot(a), p.dot(b));
  if (!points.empty()) mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Vec3& p : points) {
    const Eigen::Vector2d q = Eigen::Vector2d(p.dot(a), p.dot(b)) - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d thin = eig.eigenvectors().col(0);  // smallest eigenvalue first
  Vec3 towards_viewer = (thin.x() * a + thin.y() * b).normalized();
  // A fixed sign, so the same shape is always seen from the same side.
  const int k = [&] {
    int i = 0;
    towards_viewer.cwiseAbs().maxCoeff(&i);
    return i;
  }();
  if (towards_viewer[k] < 0) towards_viewer = -towards_viewer;
  const double deg = std::numbers::pi / 180;
  towards_viewer = Eigen::AngleAxisd(turn * deg, up) * towards_viewer;
  const Vec3 z = std::cos(tilt * deg) * towards_viewer + std::sin(tilt * deg) * up;
  const Vec3 y = (std::cos(tilt * deg) * up - std::sin(tilt * deg) * towards_viewer).normalized();
  const Vec3 x = y.cross(z);
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  return r;
}

std::vector<Vec3> side_by_side(const std::vector<std::vector<Vec3>>& shapes, double gap) {
  std::vector<Box> boxes(shapes.size());
  double widest = 0;
  for (size_t i = 0; i < shapes.size(); ++i) {
    for (const Vec3& p : shapes[i]) boxes[i].add(p);
    if (boxes[i].empty()) boxes[i].add(Vec3::Zero());
    widest = std::max(widest, boxes[i].hi.x() - boxes[i].lo.x());
  }
  std::vector<Vec3> shifts(shapes.size());
  double x = 0;
  for (size_t i = 0; i < shapes.size(); ++i) {
    const Vec3 c = (boxes[i].lo + boxes[i].hi) / 2;
    shifts[i] = Vec3(x - boxes[i].lo.x(), -c.y(), -c.z());
    x += boxes[i].hi.x() - boxes[i].lo.x() + gap * widest;
  }
  return shifts;
}

}  // namespace isoring::render
