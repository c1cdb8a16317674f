// Procedural test meshes with known geometry (flat pieces and spheres), deterministic.
#pragma once

#include "algorithms/geometry/surface.h"

namespace isoring::primitives {

// Flat width x height rectangle in z = 0, centred at the origin, with nx x ny vertices (nx, ny >= 2),
// vertex (i, j) at index j * nx + i. Each quad is split along alternating diagonals.
Surface grid(int nx, int ny, double width, double height);

// Flat disc in z = 0: vertex 0 at the centre, then `rings` concentric rings, ring k holding 6k
// evenly spaced vertices at radius k * radius / rings. Nearly equilateral triangles.
Surface disc(double radius, int rings);

// Icosahedron subdivided `subdivisions` times (each triangle into four), projected on the sphere.
// 10 * 4^s + 2 vertices.
Surface icosphere(double radius, int subdivisions);

// Two copies of `surface`, the second moved by `shift` along x (apart when the shift exceeds the
// surface's width): two components in one surface, the second's vertices numbered after the first's.
Surface two_copies(const Surface& surface, double shift);

// disc(radius, rings) whose interior vertices are jittered by up to ~40% of the ring spacing, from a
// fixed pseudo-random sequence of `seed`; no triangle is flipped. Many obtuse, thin triangles.
Surface irregular_disc(double radius, int rings, unsigned seed);

}  // namespace isoring::primitives
