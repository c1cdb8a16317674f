graph: s
vars: {source: builtin:creature, target: builtin:creature-bent, radius: 0.05}
nodes:
  src: {type: load, params: {path: "${source}"}}
  geo: {type: geodesic, in: {mesh: src.mesh}, params: {radius: "${radius}"}}
  desc: {type: descriptor, in: {geodesics: geo.geodesics}, params: {radius: "${radius}", rings: 3}}
sweep:
  radius: {linspace: [0.04, 0.06, 3]}
  desc.rings,geo.method: [1, 2]
