graph: features
description: feature phase of the thesis (Algorithm 1) - load, local geodesics, vicinity area descriptor, NMS, export
vars:
  source: builtin:creature     # a mesh file, or builtin:NAME
  radius: 0.075                # rho_B / sqrt(area); the thesis's best cat radius 10.68 is 0.076 of sqrt(area)
nodes:
  src:      {type: load, params: {path: "${source}"}}
  geo:      {type: geodesic, in: {mesh: src.mesh}, params: {method: fmm, mode: local, radius: "${radius}"}}
  desc:     {type: descriptor, in: {geodesics: geo.geodesics}, params: {radius: "${radius}", rings: 9, spacing: exponential}}
  features: {type: nms, in: {descriptor: desc.descriptor}}
  export:   {type: export_features, in: {features: features.features}, params: {csv: features.csv, ply: descriptor.ply}}
