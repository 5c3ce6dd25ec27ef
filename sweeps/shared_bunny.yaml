# A mid-sized sweep on the full Stanford bunny from the shared meshes (not in
# CI): uniform and view-dependent precision with each coherence form, unlit
# and with 2 lights, 12 frames at 1024x1024 (8 points, 96 rows). The wall
# time measurement of sweep/README.md: bench/sweep_wall.sh build sweeps/shared_bunny.yaml 3
workloads: ../../shared/data/meshes/stanford_bunny_bun_zipper.ply.xz
modes: [uniform, view-dependent]
coherence: [none, spatial, temporal]
lights: [0, 2]
frames: 12
