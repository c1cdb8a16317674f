graph: exact
description: graphs/paper.yaml with exact geodesics (CGAL) instead of fast marching, on both sides; needs a build with CGAL
vars:
  source: builtin:creature         # mesh files, or builtin:NAME (the default pair is procedural, identity ground truth)
  target: builtin:creature-bent
  truth: identity                  # identity, sym:FILE, vts:A.vts,B.vts, or empty
  truth_sym: ""                    # the left-right flipped ground truth, same forms
  radius: 0.065                    # rho_B / sqrt(area) (0.05 before the second radius; docs/results.md)
  radius_wide: 0.08                # a second feature radius, matched on its own: more starts for zoomout (the vicinities reach it)
  pictures: true                   # false: no matches.png or descriptor.png (report.html still)
nodes:
  src:      {type: load, params: {path: "${source}"}}
  tgt:      {type: load, params: {path: "${target}"}}
  geo_src:  {type: geodesic, in: {mesh: src.mesh}, params: {method: exact, radius: "${radius_wide}", centres: sample, spacing: 0.02}}
  geo_tgt:  {type: geodesic, in: {mesh: tgt.mesh}, params: {method: exact, radius: "${radius_wide}", centres: sample, spacing: 0.02}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: "${radius}", rings: 9, spacing: exponential}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: "${radius}", rings: 9, spacing: exponential}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}, params: {max_features: 60}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}, params: {max_features: 60}}
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}, params: {order: double, sd1: 0.1, tolerance: distortion, sd2: 0.1, cutoff: 0.1}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}, params: {method: hungarian, refine: ipfp}}
  refine:   {type: refine, in: {correspondences: match.correspondences, source: geo_src.geodesics, target: geo_tgt.geodesics}, params: {iterations: 1}}
  starts:   {type: alternatives, in: {first: refine.correspondences, second: match.correspondences}}
  desc_w_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: "${radius_wide}", rings: 9, spacing: exponential}}
  desc_w_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: "${radius_wide}", rings: 9, spacing: exponential}}
  feat_w_src: {type: nms, in: {descriptor: desc_w_src.descriptor}, params: {max_features: 60}}
  feat_w_tgt: {type: nms, in: {descriptor: desc_w_tgt.descriptor}, params: {max_features: 60}}
  affinity_w: {type: affinity, in: {source: feat_w_src.features, target: feat_w_tgt.features}, params: {order: double, sd1: 0.1, tolerance: distortion, sd2: 0.1, cutoff: 0.1}}
  spectral_w: {type: spectral, in: {affinity: affinity_w.affinity}}
  match_w:  {type: discretize, in: {scores: spectral_w.scores}, params: {method: hungarian, refine: ipfp}}
  refine_w: {type: refine, in: {correspondences: match_w.correspondences, source: geo_src.geodesics, target: geo_tgt.geodesics}, params: {iterations: 1}}
  starts_w: {type: alternatives, in: {first: refine_w.correspondences, second: match_w.correspondences}}
  all_starts: {type: join, in: {first: starts.hypotheses, second: starts_w.hypotheses}}
  lap_src:  {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 60}}
  lap_tgt:  {type: laplacian, in: {mesh: tgt.mesh}, params: {eigenpairs: 60}}
  # distortion_weight: 10 - last, every run ranked again with its diffusion-distance distortion over sample pairs added (a limb on the wrong part keeps distances worse)
  zoomout:  {type: zoomout, in: {hypotheses: all_starts.hypotheses, source: lap_src.basis, target: lap_tgt.basis}, params: {k_end: 60, orientation: any, follow_agreement: 0.9, repair_rounds: 3, distortion_weight: 10}}
  # landmarks: the error nodes' landmark fields, made while a core waits for the Laplacians rather than after the map
  marks:    {type: landmarks, in: {geodesics: geo_tgt.geodesics}, params: {truth: "${truth}"}}
  error:    {type: error, in: {correspondences: zoomout.correspondences, geodesics: marks.geodesics}, params: {truth: "${truth}", truth_sym: "${truth_sym}"}}
  dense_error: {type: error, in: {correspondences: zoomout.dense_map, geodesics: marks.geodesics}, params: {truth: "${truth}", truth_sym: "${truth_sym}", prefix: dense_, listed_only: true, exact_within: 0.1}}
  dense_export: {type: export_dense_map, in: {map: zoomout.dense_map}}
  export:   {type: export_correspondences, in: {correspondences: zoomout.correspondences, metrics: error.metrics}}
  picture:  {type: picture_matches, in: {correspondences: zoomout.correspondences, source: feat_src.features, target: feat_tgt.features}, params: {draw: "${pictures}"}}
  heatmap:  {type: picture_descriptor, in: {source: desc_src.descriptor, target: desc_tgt.descriptor}, params: {draw: "${pictures}"}}
