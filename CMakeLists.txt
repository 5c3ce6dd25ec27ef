cmake_minimum_required(VERSION 3.25)
# C is needed by Debian's VTK/MPI and by the C client test of the driver API.
project(vpsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(VPSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VPSIM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VPSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(VPSIM_BUILD_FUZZERS "Build the libFuzzer targets (needs clang++)" OFF)

include(cmake/warnings.cmake)
if(VPSIM_BUILD_FUZZERS)
  # Coverage and AddressSanitizer in every library the fuzz targets link.
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(LibLZMA REQUIRED)
# Analysis and reports (issue 7): MPI spreads sweep points over ranks, Ceres
# fits throughput models, VTK writes .vtp files, pictures and charts. Debian's
# VTK needs MPI's C component found before it.
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Ceres REQUIRED)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOImage RenderingCore RenderingOpenGL2
  RenderingAnnotation RenderingFreeType InteractionStyle ChartsCore
  ViewsContext2D RenderingContextOpenGL2)
# viz/ asks XOpenDisplay before VTK makes a window (VTK aborts without one).
find_package(X11 REQUIRED)

add_subdirectory(core)
add_subdirectory(chip_model)
add_subdirectory(driver)
add_subdirectory(api)
add_subdirectory(workloads)
add_subdirectory(analysis)
add_subdirectory(fit)
add_subdirectory(viz)
add_subdirectory(tools)
add_subdirectory(sweep)
add_subdirectory(report)

if(VPSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# After enable_testing: the examples register ctest tests.
add_subdirectory(examples)
if(VPSIM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(VPSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
