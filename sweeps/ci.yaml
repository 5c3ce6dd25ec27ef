# CI-sized sweep on the bundled bunny (data/meshes): 2 chips x 3 modes x 2
# coherence x 2 tolerances x unlit and 2 lights, 2 frames at 128x128; the
# uniform and float32 points' coherence collapses (skipped and counted).
# Runs in about a second; tests/sweep/mpi_sweep_test.cmake runs it on 1 and
# 2 ranks and compares the tables byte for byte.
workloads: bundled
chips: [geforce2, wide-simd]
modes: [uniform, view-dependent, float32]
coherence: [none, spatial]
tolerances_px: [0.5, 1]
lights: [0, 2]
frames: 2
width: 128
height: 128
