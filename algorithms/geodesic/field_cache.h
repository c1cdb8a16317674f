// A distance oracle that remembers whole distance fields from single vertices. The affinity (distances
// among the features), the refine node (fields from the same features) and the error node all ask for
// fields from the same vertices of a mesh; each is computed once. Results are exactly the wrapped
// oracle's. Thread-safe.
#pragma once

#include "algorithms/geodesic/distance_oracle.h"

#include <cstddef>
#include <memory>

namespace isoring::geodesic {

// Fields past `max_bytes` in all clear the cache (it refills on demand).
std::unique_ptr<DistanceOracle> make_field_cache(std::shared_ptr<const DistanceOracle> inner, std::size_t max_bytes);

}  // namespace isoring::geodesic
