# 2,000 atoms as instanced UV spheres (16 slices, 8 stacks: 224 triangles
# each, 448,000 drawn per frame), along a seeded random walk; two copies of
# the molecule, the second rotated and moved aside.
name: molecule
viewport: {width: 1024, height: 1024}
precision: {mode: uniform, tolerance_px: 1.0}
camera:
  fov_degrees: 50
  path: {type: orbit, frames: 24, distance_scale: 1.1, elevation_degrees: 15}
meshes:
  protein: {procedural: {type: molecule, atoms: 1000, segments: 16, bond_length: 1.5, seed: 11}}
materials:
  carbon: {diffuse: [0.3, 0.3, 0.3], specular: [1, 1, 1], shininess: 32}
lights:
  - {type: directional, direction: [0, 0, 1]}
objects:
  - mesh: protein
    material: carbon
    instances:
      - {}
      - {rotate: {axis: [1, 1, 0], degrees: 120}, translate: [40, 0, 0]}
