# The bundled bunny, orbited as `vpsim run` does by default, with a second,
# smaller bunny instanced beside it.
name: bunny orbit
chip: geforce2
viewport: {width: 1024, height: 1024}
precision: {mode: uniform, tolerance_px: 1.0}
camera:
  fov_degrees: 60
  far_over_near: 100
  path: {type: orbit, frames: 36, elevation_degrees: 20}
meshes:
  bunny: {file: ../data/meshes/stanford_bunny_bun_zipper_res3.ply.xz}
materials:
  clay: {diffuse: [0.8, 0.6, 0.5], specular: [0.2, 0.2, 0.2], shininess: 16}
lights:
  - {type: directional, direction: [0.3, 1, 0.5]}
objects:
  - mesh: bunny
    material: clay
    instances:
      - {}
      - {translate: [0.2, 0, 0], scale: 0.5, rotate: {axis: [0, 1, 0], degrees: 90}}
