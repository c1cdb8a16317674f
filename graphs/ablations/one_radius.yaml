graph: one_radius
description: graphs/paper.yaml with one feature radius (0.05), as it was before the second one (no _w nodes); the second radius costs 3% of the wall time on the full-resolution cat and 8% on michael; 144 rather than 147 of the 151 tosca5k pairs at or under 0.10 (2026-12-21, with file-order samples)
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
  refine:   {type: refine, in: {correspondences: match.correspondences, source: geo_src.geodesics, target: geo_tgt.geodesics}, params: {iterations: 1}}
  starts:   {type: alternatives, in: {first: refine.correspondences, second: match.correspondences}}
  lap_src:  {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 60}}
  lap_tgt:  {type: laplacian, in: {mesh: tgt.mesh}, params: {eigenpairs: 60}}
  # distortion_weight: 10 - last, every run ranked again with its diffusion-distance distortion over sample pairs added (a limb on the wrong part keeps distances worse)
  zoomout:  {type: zoomout, in: {hypotheses: starts.hypotheses, source: lap_src.basis, target: lap_tgt.basis}, params: {k_end: 60, orientation: any, follow_agreement: 0.9, repair_rounds: 3, distortion_weight: 10}}
  # landmarks: the error nodes' landmark fields, made while a core waits for the Laplacians rather than after the map
  marks:    {type: landmarks, in: {geodesics: geo_tgt.geodesics}, params: {truth: "${truth}"}}
  error:    {type: error, in: {correspondences: zoomout.correspondences, geodesics: marks.geodesics}, params: {truth: "${truth}", truth_sym: "${truth_sym}"}}
  dense_error: {type: error, in: {correspondences: zoomout.dense_map, geodesics: marks.geodesics}, params: {truth: "${truth}", truth_sym: "${truth_sym}", prefix: dense_, listed_only: true, exact_within: 0.1}}
  dense_export: {type: export_dense_map, in: {map: zoomout.dense_map}}
  export:   {type: export_correspondences, in: {correspondences: zoomout.correspondences, metrics: error.metrics}}
  picture:  {type: picture_matches, in: {correspondences: zoomout.correspondences, source: feat_src.features, target: feat_tgt.features}, params: {draw: "${pictures}"}}
  heatmap:  {type: picture_descriptor, in: {source: desc_src.descriptor, target: desc_tgt.descriptor}, params: {draw: "${pictures}"}}
