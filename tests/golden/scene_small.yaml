# The scene behind tests/golden/scene_small_v1.vpt (see
# tests/e2e/scene_test.cpp, GoldenTraceReplaysBitIdentically, for how to
# regenerate both): one of each procedural generator, tiny, 3 frames.
name: golden small
viewport: {width: 256, height: 256}
precision: {mode: uniform, tolerance_px: 1.0}
camera:
  fov_degrees: 60
  path: {type: orbit, frames: 3, elevation_degrees: 25}
meshes:
  ground: {procedural: {type: terrain, cells: 6, size: 4, height: 0.5, seed: 5}}
  rack: {procedural: {type: assembly, parts: 6, part_types: 4, segments: 6, seed: 5}}
  atoms: {procedural: {type: molecule, atoms: 5, segments: 6, seed: 5}}
objects:
  - {mesh: ground}
  - {mesh: rack, transform: {translate: [0, 1, 0], scale: 0.5}}
  - {mesh: atoms, fit: 0.8, transform: {translate: [1, 1.5, 0]}}
