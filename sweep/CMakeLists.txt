# sweep: grids of `vpsim run`s (spec files, canonical expansion, journal for
# resuming, results tables) spread over MPI ranks when launched by mpirun.
# It runs each point through vpsim::Run (tools/run_command.h).
find_package(yaml-cpp REQUIRED)
vpsim_module(vpsim_sweep DEPS vpsim_core vpsim_tool_lib
  PRIVATE_DEPS yaml-cpp MPI::MPI_CXX)
