# workloads: mesh loading (OpenMesh, .xz through liblzma), camera paths,
# scene files (yaml-cpp), procedural scenes, trace reading and replay
# (through the API).
find_package(yaml-cpp REQUIRED)
vpsim_module(vpsim_workloads DEPS vpsim_core vpsim_api
  PRIVATE_DEPS OpenMeshCore LibLZMA::LibLZMA yaml-cpp)
