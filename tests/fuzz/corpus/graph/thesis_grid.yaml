graph: thesis_grid
description: >-
  the thesis's main benchmark (section 6.2, figure 6.5): 9 base radii x 9 sd1 x 9 sd2 = 729 matchings of one
  pair with the 1-isoring (scalar) descriptor, in scale-free units. The thesis takes base radii between the
  mean longest edge l_max and 2 l_max, sd1 in [0.1, 0.9] and sd2 from l_max to L_max / 8 (L_max the longest
  geodesic), which keeps 20 to 44 features. Here radii from 0.065 to 0.105 of sqrt(area) keep 42 to 11 features
  on tosca5k cats (the thesis's best cat radius, 0.076, is inside); sd2 is a length (absolute tolerance) from
  0.04 to 0.24 of sqrt(area), a cat's L_max / 8 being about 0.24. The geodesics
  reach the largest radius once per mesh, so every point shares them. Hungarian matching; run it again with
  match.method=greedy for the thesis's other half of figure 6.5.
vars:
  source: builtin:creature         # mesh files, or builtin:NAME (procedural, identity ground truth)
  target: builtin:creature-bent
  truth: identity                  # identity, sym:FILE, vts:A.vts,B.vts, or empty
  truth_sym: ""                    # the left-right flipped ground truth, same forms
  radius: 0.075                    # rho_B / sqrt(area)
  reach: 0.105                     # how far the geodesic vicinities reach: the largest radius swept
nodes:
  src:      {type: load, params: {path: "${source}"}}
  tgt:      {type: load, params: {path: "${target}"}}
  geo_src:  {type: geodesic, in: {mesh: src.mesh}, params: {method: fmm, radius: "${reach}", centres: all}}
  geo_tgt:  {type: geodesic, in: {mesh: tgt.mesh}, params: {method: fmm, radius: "${reach}", centres: all}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: "${radius}", rings: 1, area: whole}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: "${radius}", rings: 1, area: whole}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}}
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}, params: {order: double, sd1: 0.1, tolerance: absolute, sd2: 0.05, cutoff: 0.001, conflicts: zero}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}, params: {method: hungarian, refine: none}}
  error:    {type: error, in: {correspondences: match.correspondences, geodesics: geo_tgt.geodesics}, params: {truth: "${truth}", truth_sym: "${truth_sym}"}}
sweep:
  radius: {linspace: [0.065, 0.105, 9]}
  affinity.sd1: {linspace: [0.1, 0.9, 9]}
  affinity.sd2: {linspace: [0.04, 0.24, 9]}
