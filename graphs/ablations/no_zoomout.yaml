graph: no_zoomout
description: graphs/paper.yaml without the laplacian and zoomout nodes; error and export take the trilateration (refine.correspondences) directly
vars:
  source: builtin:creature         # mesh files, or builtin:NAME (the default pair is procedural, identity ground truth)
  target: builtin:creature-bent
  truth: identity                  # identity, sym:FILE, vts:A.vts,B.vts, or empty
  truth_sym: ""                    # the left-right flipped ground truth, same forms
  radius: 0.05                     # rho_B / sqrt(area)
  pictures: true                   # false: no matches.png or descriptor.png (report.html still)
nodes:
  src:      {type: load, params: {path: "${source}"}}
  tgt:      {type: load, params: {path: "${target}"}}
  geo_src:  {type: geodesic, in: {mesh: src.mesh}, params: {method: fmm, radius: "${radius}", centres: sample, spacing: 0.02}}
  geo_tgt:  {type: geodesic, in: {mesh: tgt.mesh}, params: {method: fmm, radius: "${radius}", centres: sample, spacing: 0.02}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: "${radius}", rings: 9, spacing: exponential}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: "${radius}", rings: 9, spacing: exponential}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}, params: {max_features: 60}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}, params: {max_features: 60}}
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}, params: {order: double, sd1: 0.1, tolerance: distortion, sd2: 0.1, cutoff: 0.1}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}, params: {method: hungarian, refine: ipfp}}
  refine:   {type: refine, in: {correspondences: match.correspondences, source: geo_src.geodesics, target: geo_tgt.geodesics}}
  # landmarks: the error nodes' landmark fields, made while a core waits for the Laplacians rather than after the map
  marks:    {type: landmarks, in: {geodesics: geo_tgt.geodesics}, params: {truth: "${truth}"}}
  error:    {type: error, in: {correspondences: refine.correspondences, geodesics: marks.geodesics}, params: {truth: "${truth}", truth_sym: "${truth_sym}"}}
  export:   {type: export_correspondences, in: {correspondences: refine.correspondences, metrics: error.metrics}}
  picture:  {type: picture_matches, in: {correspondences: refine.correspondences, source: feat_src.features, target: feat_tgt.features}, params: {draw: "${pictures}"}}
  heatmap:  {type: picture_descriptor, in: {source: desc_src.descriptor, target: desc_tgt.descriptor}, params: {draw: "${pictures}"}}
