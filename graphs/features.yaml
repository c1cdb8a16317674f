graph: features
description: feature phase of the thesis (Algorithm 1) - load, local geodesics, vicinity area descriptor, NMS, export
vars:
  source: builtin:creature     # a mesh file, or builtin:NAME
  radius: 0.05                 # rho_B / sqrt(area), graphs/paper.yaml's until it matched at 0.065 and 0.08 (the thesis's best cat radius was 0.076)
nodes:
  src:      {type: load, params: {path: "${source}"}}
  geo:      {type: geodesic, in: {mesh: src.mesh}, params: {method: fmm, mode: local, radius: "${radius}", centres: sample, spacing: 0.02}}
  desc:     {type: descriptor, in: {geodesics: geo.geodesics}, params: {radius: "${radius}", rings: 9, spacing: exponential}}
  features: {type: nms, in: {descriptor: desc.descriptor}}
  export:   {type: export_features, in: {features: features.features}, params: {csv: features.csv, ply: descriptor.ply}}
