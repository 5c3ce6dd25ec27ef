# Google Benchmark programs: simulator speed as ratios against a baseline
# measured in the same run.
# bench_fixtures.cpp: what the programs share (bench_fixtures.h).
add_library(vpsim_bench_fixtures STATIC bench_fixtures.cpp)
target_link_libraries(vpsim_bench_fixtures PUBLIC vpsim_api vpsim_workloads
  benchmark::benchmark)
target_include_directories(vpsim_bench_fixtures PUBLIC ${PROJECT_SOURCE_DIR})
vpsim_target_defaults(vpsim_bench_fixtures)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE vpsim_tool_lib vpsim_bench_fixtures
    benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    VPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VPSIM_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
  vpsim_target_defaults(${name})
endforeach()
# The lighting benchmark compares with Mesa llvmpipe when OSMesa is there.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(BENCH_OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
if(TARGET lighting_bench)
  if(BENCH_OSMESA_FOUND)
    target_link_libraries(lighting_bench PRIVATE PkgConfig::BENCH_OSMESA)
    target_compile_definitions(lighting_bench PRIVATE VPSIM_HAVE_OSMESA=1)
  else()
    message(STATUS "OSMesa not found: lighting_bench runs without the Mesa baseline")
    target_compile_definitions(lighting_bench PRIVATE VPSIM_HAVE_OSMESA=0)
  endif()
endif()
if(TARGET sweep_bench)
  target_link_libraries(sweep_bench PRIVATE vpsim_sweep)
endif()
