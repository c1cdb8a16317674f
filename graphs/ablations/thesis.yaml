graph: thesis
description: >-
  the thesis's own settings (chapters 4-6), which differ from graphs/paper.yaml in several places: radius 0.075,
  a vicinity around every vertex, 9 exponential isorings of whole triangles, double-order affinity with the
  absolute tolerance (sd2 a length, 0.05 of sqrt(area)), sd1 0.1, cutoff 0.001, Hungarian without IPFP, and no
  refine node. The geodesic mode stays local rather than the thesis's all_pairs map: both hold distances from
  the same propagations, and with symmetric distances (method dijkstra) they give identical results; with fmm,
  all_pairs averages the two directions, (D_ij + D_ji) / 2, which can move a few features. For the literal map on
  a small mesh, add geo_src.mode=all_pairs geo_tgt.mode=all_pairs.
vars:
  source: builtin:creature         # mesh files, or builtin:NAME (the default pair is procedural, identity ground truth)
  target: builtin:creature-bent
  truth: identity                  # identity, sym:FILE, vts:A.vts,B.vts, or empty
  truth_sym: ""                    # the left-right flipped ground truth, same forms
  radius: 0.075                    # rho_B / sqrt(area); the thesis's best cat radius 10.68 is 0.076 of sqrt(area)
  pictures: true                   # false: no matches.png or descriptor.png (report.html still)
nodes:
  src:      {type: load, params: {path: "${source}"}}
  tgt:      {type: load, params: {path: "${target}"}}
  geo_src:  {type: geodesic, in: {mesh: src.mesh}, params: {method: fmm, mode: local, radius: "${radius}", centres: all}}
  geo_tgt:  {type: geodesic, in: {mesh: tgt.mesh}, params: {method: fmm, mode: local, radius: "${radius}", centres: all}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: "${radius}", rings: 9, spacing: exponential, area: whole}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: "${radius}", rings: 9, spacing: exponential, area: whole}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}}
  # sd2 0.05 of sqrt(area): the thesis's cat sd2 6.88 over sqrt(area) 140 is 0.049
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}, params: {order: double, sd1: 0.1, tolerance: absolute, sd2: 0.05, cutoff: 0.001, conflicts: zero}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}, params: {method: hungarian, refine: none}}
  # landmarks: the error nodes' landmark fields, made while a core waits for the Laplacians rather than after the map
  marks:    {type: landmarks, in: {geodesics: geo_tgt.geodesics}, params: {truth: "${truth}"}}
  error:    {type: error, in: {correspondences: match.correspondences, geodesics: marks.geodesics}, params: {truth: "${truth}", truth_sym: "${truth_sym}"}}
  export:   {type: export_correspondences, in: {correspondences: match.correspondences, metrics: error.metrics}}
  picture:  {type: picture_matches, in: {correspondences: match.correspondences, source: feat_src.features, target: feat_tgt.features}, params: {draw: "${pictures}"}}
  heatmap:  {type: picture_descriptor, in: {source: desc_src.descriptor, target: desc_tgt.descriptor}, params: {draw: "${pictures}"}}
