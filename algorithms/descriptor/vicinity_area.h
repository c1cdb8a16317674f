// The vicinity area descriptor (thesis section 4.2-4.3): for a vertex v and a geodesic radius rho,
// the area of the surface within rho of v, divided by pi*rho^2 (the area of a flat disc), for R
// nested isorings.
#pragma once

#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/geometry/surface.h"

#include <Eigen/Core>

#include <vector>

namespace isoring::descriptor {

enum class Spacing { exponential, linear };

// The R ring radii in ascending order, the last one rho_B.
//   linear:       rho_d = rho_B * d / R
//   exponential:  rho_d = rho_B * (1/R)^((R-d)/(R-1)), a geometric sequence from rho_B/R to rho_B.
// Eq. 4.2 of the thesis, rho_d = rho_B^(d/R), depends on the unit of length (for rho_B < 1 the inner
// rings come out larger than rho_B); the geometric sequence above is its scale-free form, with the
// same innermost ring as the linear spacing. For the thesis's best cat setting (rho_B = 10.68 TOSCA
// units, R = 9) eq. 4.2 gives an innermost ring of 0.12 rho_B; this gives 0.11 rho_B.
std::vector<double> ring_radii(double base_radius, int rings, Spacing spacing);

enum class Area {
  whole,    // the thesis: triangles whose three vertices lie within rho
  partial,  // also the part of each triangle cut by the isoline (distances linear along edges)
};

struct Options {
  std::vector<double> radii;  // ascending; the balls must reach the largest
  Area area = Area::whole;
};

// Area of the part of a triangle where the linearly interpolated distance is <= rho, as a
// fraction of the triangle's area.
double inside_fraction(double d0, double d1, double d2, double rho);

// One row of R normalized vicinity areas per ball (per vertex, or per centre when the balls have them).
Eigen::MatrixXd vicinity_areas(const Surface& surface, const geodesic::Balls& balls, const Options& options);

// One vertex's ring areas from its ball (distances within and just outside the largest radius);
// `distance` is scratch of size #V filled with +inf, returned clean.
Eigen::VectorXd vicinity_area_at(const Surface& surface, std::span<const geodesic::Reached> ball,
                                 const Options& options, std::vector<double>& distance);

}  // namespace isoring::descriptor
