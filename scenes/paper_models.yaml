# The paper's models (§8, Table 1: Bunny 69K, DHFR 145K, Dragon 202K, Venus,
# AMR, Buddha) where the shared meshes have them: the full Stanford bunny
# (69,451 triangles), a DHFR molecular surface generated from PDB 5DFR
# (142,216 triangles, a stand-in for the paper's 145K model) and the Stanford
# dragon at its res3 decimation (47,794 triangles, not the paper's 202K).
# Venus, AMR and Buddha are not in ../shared/data/meshes. Each mesh is
# optional: one that is absent is skipped with a message (the project's
# checkout has ../shared next to it on the lab machines, not elsewhere).
name: paper models
viewport: {width: 1024, height: 1024}
precision: {mode: view-dependent, tolerance_px: 1.0}
camera:
  fov_degrees: 60
  far_over_near: 100
  path: {type: orbit, frames: 36, elevation_degrees: 20}
meshes:
  bunny: {file: ../../shared/data/meshes/stanford_bunny_bun_zipper.ply.xz, optional: true}
  dhfr: {file: ../../shared/data/meshes/dhfr_5dfr_blobby_surface.obj.xz, optional: true}
  dragon: {file: ../../shared/data/meshes/stanford_dragon_vrip_res3.ply.xz, optional: true}
objects:
  - {mesh: bunny, fit: 1, transform: {translate: [-2.2, 0, 0]}}
  - {mesh: dhfr, fit: 1}
  - {mesh: dragon, fit: 1, transform: {translate: [2.2, 0, 0]}}
