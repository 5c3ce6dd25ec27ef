# tools: the vpsim command-line program. Its commands live in a library so the
# end-to-end tests can call them.
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM tool_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
if(tool_sources)
  add_library(vpsim_tool_lib STATIC ${tool_sources})
  target_include_directories(vpsim_tool_lib PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(vpsim_tool_lib PUBLIC vpsim_api vpsim_workloads vpsim_analysis)
  vpsim_target_defaults(vpsim_tool_lib)
  add_executable(vpsim main.cpp)
  target_link_libraries(vpsim PRIVATE vpsim_tool_lib)
  vpsim_target_defaults(vpsim)
endif()
