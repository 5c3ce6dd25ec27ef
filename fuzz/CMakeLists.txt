# libFuzzer targets, one per parser (scripts/fuzz.sh builds and runs them
# all; CI through scripts/test.sh): built with -DVPSIM_BUILD_FUZZERS=ON and
# -DCMAKE_CXX_COMPILER=clang++ (the root CMakeLists.txt then instruments every
# library for coverage and AddressSanitizer). Run, e.g.:
#   build-fuzz/fuzz/fuzz_trace_reader -max_total_time=60 CORPUS_DIR
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VPSIM_BUILD_FUZZERS needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
endif()
foreach(name trace_reader scene_reader mesh_loader)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE vpsim_workloads)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  vpsim_target_defaults(fuzz_${name})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The sweep's spec, results-table and point-journal readers (sweep/).
add_executable(fuzz_sweep_readers fuzz_sweep_readers.cpp)
target_link_libraries(fuzz_sweep_readers PRIVATE vpsim_sweep)
target_include_directories(fuzz_sweep_readers PRIVATE ${PROJECT_SOURCE_DIR})
vpsim_target_defaults(fuzz_sweep_readers)
target_compile_options(fuzz_sweep_readers PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_sweep_readers PRIVATE -fsanitize=fuzzer)
