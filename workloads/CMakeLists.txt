# workloads: mesh loading (OpenMesh, .xz through liblzma), camera paths.
vpsim_module(vpsim_workloads DEPS vpsim_core
  PRIVATE_DEPS OpenMeshCore LibLZMA::LibLZMA)
