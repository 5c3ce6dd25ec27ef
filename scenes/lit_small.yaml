# A small lit scene (§6): one of each procedural generator under a
# directional, a point and a spot light, with three materials (one shiny) and
# one object left on GL's default material. `vpsim run` checks every
# vertex's colour against the double lighting reference (1 LSB of the colour
# bits); tests/e2e/scene_test.cpp runs it and records and replays it.
name: lit small
viewport: {width: 512, height: 512}
precision: {mode: uniform, tolerance_px: 1.0}
camera:
  fov_degrees: 60
  path: {type: orbit, frames: 12, elevation_degrees: 30}
meshes:
  ground: {procedural: {type: terrain, cells: 12, size: 4, height: 0.5, seed: 7}}
  rack: {procedural: {type: assembly, parts: 8, part_types: 4, segments: 8, seed: 7}}
  atoms: {procedural: {type: molecule, atoms: 6, segments: 8, seed: 7}}
materials:
  grass: {ambient: [0.1, 0.2, 0.1], diffuse: [0.3, 0.6, 0.2]}
  steel: {diffuse: [0.5, 0.5, 0.55], specular: [0.8, 0.8, 0.8], shininess: 64}
  glow: {diffuse: [0.6, 0.2, 0.2], emission: [0.1, 0.0, 0.0], specular: [0.3, 0.3, 0.3], shininess: 8}
lights:
  - {type: directional, direction: [0.5, 1, 0.2], diffuse: [0.6, 0.57, 0.54], specular: [0.5, 0.5, 0.5]}
  - {type: point, position: [-2, 2, 1], diffuse: [0.3, 0.3, 0.4], attenuation: {constant: 1, linear: 0.2, quadratic: 0.05}}
  - {type: spot, position: [0, 3, 0], spot_direction: [0, -1, 0], spot_exponent: 4, spot_cutoff_degrees: 40, diffuse: [0.4, 0.4, 0.3], ambient: [0.05, 0.05, 0.05]}
objects:
  - {mesh: ground, material: grass}
  - {mesh: rack, material: steel, transform: {translate: [0, 1, 0], scale: 0.5}}
  - {mesh: atoms, material: glow, fit: 0.8, transform: {translate: [1, 1.5, 0]}}
  - {mesh: atoms, fit: 0.4, transform: {translate: [-1, 1.2, 0.5]}}
