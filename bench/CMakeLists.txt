# Google Benchmark programs: simulator speed as ratios against a baseline
# measured in the same run.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE vpsim_tool_lib benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    VPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VPSIM_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
  vpsim_target_defaults(${name})
endforeach()
