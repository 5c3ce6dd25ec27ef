# tools: the vpsim command-line program. Its commands live in a library so the
# end-to-end tests can call them. `vpsim sweep` (sweep_command.cpp) sits on
# the sweep module, which runs its points through this library, so it is
# built into the program (and vpsim_sweep_command for tests) instead.
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM tool_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sweep_command.cpp)
if(tool_sources)
  add_library(vpsim_tool_lib STATIC ${tool_sources})
  target_include_directories(vpsim_tool_lib PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(vpsim_tool_lib PUBLIC vpsim_api vpsim_workloads vpsim_analysis vpsim_fit
    vpsim_viz)
  vpsim_target_defaults(vpsim_tool_lib)
  add_library(vpsim_sweep_command STATIC sweep_command.cpp)
  target_link_libraries(vpsim_sweep_command PUBLIC vpsim_sweep)
  vpsim_target_defaults(vpsim_sweep_command)
  add_executable(vpsim main.cpp)
  # MPI: `mpirun -n N vpsim sweep` (sweep/mpi_session.h); plain runs never
  # initialise it.
  target_link_libraries(vpsim PRIVATE vpsim_tool_lib vpsim_sweep_command MPI::MPI_CXX)
  vpsim_target_defaults(vpsim)
endif()
if(TARGET vpsim_tool_lib)
  target_compile_definitions(vpsim_tool_lib PRIVATE VPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
