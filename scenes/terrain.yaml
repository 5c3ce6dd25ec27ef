# A procedural terrain (fractal value noise) flown over from one corner to
# the other: 2 x 256^2 = 131,072 triangles. `cells` sets the size
# (2 cells^2 triangles: 708 gives 1,002,528).
name: terrain fly-over
viewport: {width: 1024, height: 768}
precision: {mode: view-dependent, tolerance_px: 1.0}
camera:
  fov_degrees: 60
  near: 0.05
  far_over_near: 400
  path:
    type: fly-through
    interpolation: catmull-rom
    frames: 48
    keys:
      - {frame: 0, eye: [-6, 3, -6], target: [0, 0, 0]}
      - {frame: 16, eye: [-2, 1.5, 3], target: [2, 0, 0]}
      - {frame: 32, eye: [3, 1.2, 2], target: [0, 0, -2]}
      - {frame: 47, eye: [6, 2.5, -5], target: [0, 0, 0]}
meshes:
  ground:
    procedural: {type: terrain, cells: 256, size: 10, height: 1.5, octaves: 6, roughness: 0.5, seed: 7}
materials:
  grass: {ambient: [0.1, 0.2, 0.1], diffuse: [0.3, 0.6, 0.2]}
lights:
  - {type: directional, direction: [0.5, 1, 0.2], diffuse: [1, 0.95, 0.9]}
objects:
  - {mesh: ground, material: grass}
