// The Laplace-Beltrami basis needs Spectra; a test that builds one skips, saying why, in a build without it.
#pragma once

#include "algorithms/spectral/laplace.h"

#include <doctest/doctest.h>

namespace isoring::testing {

inline bool skipped_without_spectra() {
  if (laplace::available()) return false;
  MESSAGE("skipped: this build has no Spectra, which the Laplace-Beltrami basis needs");
  return true;
}

}  // namespace isoring::testing
