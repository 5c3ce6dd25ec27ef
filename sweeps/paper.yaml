# The paper's settings (§8) on the shared meshes (../shared/data/meshes, not
# in CI): Table 1's models at 1024x1024, 1 px, float32 against uniform and
# view-dependent precision with each coherence form, unlit and lit (Figure 8's
# lights), 36 frames of an orbit. Not bundled: run it locally, e.g.
#   mpirun -n 2 vpsim sweep sweeps/paper.yaml --out paper-sweep
workloads:
  - ../../shared/data/meshes/stanford_bunny_bun_zipper.ply.xz
  - ../../shared/data/meshes/stanford_dragon_vrip_res3.ply.xz
  - ../../shared/data/meshes/dhfr_5dfr_blobby_surface.obj.xz
chips: geforce2
modes: [float32, uniform, view-dependent]
coherence: [none, spatial, temporal, spatial+temporal]
lights: [0, 1, 2, 4, 8]
tolerances_px: 1
frames: 36
width: 1024
height: 1024
