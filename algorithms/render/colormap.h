// Colours for pictures: a perceptual heat map for scalar fields and a hue wheel for labels.
#pragma once

#include <Eigen/Core>

namespace isoring::colormap {

using Colour = Eigen::Vector3f;  // RGB in [0, 1]

// Matplotlib's viridis, from dark blue (t = 0) to yellow (t = 1); t is clamped.
Colour viridis(double t);

// Hue in [0, 1) around the wheel, saturation and value in [0, 1].
Colour hsv(double hue, double saturation, double value);

}  // namespace isoring::colormap
