# workloads: mesh loading (OpenMesh, .xz through liblzma), camera paths, trace
# reading and replay (through the API).
vpsim_module(vpsim_workloads DEPS vpsim_core vpsim_api
  PRIVATE_DEPS OpenMeshCore LibLZMA::LibLZMA)
