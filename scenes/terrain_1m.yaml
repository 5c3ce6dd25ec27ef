# The scale measurement's scene: a 708 x 708-cell terrain, 2 x 708^2 =
# 1,002,528 triangles (502,681 vertices) in one static buffer, orbited.
name: terrain 1M triangles
viewport: {width: 1024, height: 1024}
precision: {mode: uniform, tolerance_px: 1.0}
camera:
  fov_degrees: 60
  far_over_near: 100
  path: {type: orbit, frames: 8, elevation_degrees: 30}
meshes:
  ground: {procedural: {type: terrain, cells: 708, size: 20, height: 3, octaves: 8, seed: 1}}
objects:
  - {mesh: ground}
