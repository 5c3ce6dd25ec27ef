# One GoogleTest executable per module folder under tests/: every *_test.cpp
# in tests/<module>/ links that module's library.
include(GoogleTest)

function(vpsim_test_suite module library)
  file(GLOB sources CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target ${module}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${library} GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    VPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VPSIM_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
  vpsim_target_defaults(${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "VPSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

vpsim_test_suite(core vpsim_core)
vpsim_test_suite(chip_model vpsim_chip)
# The chip's tests build their streams with the driver's encoder.
target_link_libraries(chip_model_tests PRIVATE vpsim_driver)
vpsim_test_suite(driver vpsim_driver)
vpsim_test_suite(api vpsim_api)
# The API suites compare against the analysis module's GL reference.
if(TARGET api_tests)
  target_link_libraries(api_tests PRIVATE vpsim_analysis)
endif()
# A C11 client of vp.h alone: the header must be valid C and link from C.
add_executable(api_c_client ${CMAKE_CURRENT_SOURCE_DIR}/api/c_client.c)
set_target_properties(api_c_client PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_link_libraries(api_c_client PRIVATE vpsim_api)
vpsim_target_defaults(api_c_client)
target_compile_options(api_c_client PRIVATE -Wshadow -Wconversion)
add_test(NAME api_c_client COMMAND api_c_client)
vpsim_test_suite(workloads vpsim_workloads)
vpsim_test_suite(analysis vpsim_analysis)
vpsim_test_suite(sweep vpsim_sweep)
# viz (issue 7): .vtp, pictures and charts; the suites run `vpsim run`, read
# the files back with VTK and decode the PNGs. Picture and chart tests need
# an X display: the discovered tests skip without one (saying why), and
# viz_pictures runs them under `xvfb-run -a` when xvfb-run is found;
# viz_no_display runs the no-display path with DISPLAY unset.
vpsim_test_suite(viz vpsim_viz)
if(TARGET viz_tests)
  target_link_libraries(viz_tests PRIVATE vpsim_tool_lib VTK::CommonCore
    VTK::CommonDataModel VTK::IOXML VTK::IOImage)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_test(NAME viz_pictures COMMAND ${XVFB_RUN} -a $<TARGET_FILE:viz_tests>
      --gtest_filter=Picture*:Chart*)
    if(VPSIM_SANITIZE)
      # Mesa's GL driver (llvmpipe) leaves 6 small callocs (336 bytes) that
      # LeakSanitizer reports from a module already unloaded at exit, so no
      # suppression can name them: leak checking is off for this process
      # only (ASan and UBSan still run); every other viz test is checked.
      set_tests_properties(viz_pictures PROPERTIES ENVIRONMENT
        "ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1")
    endif()
  else()
    message(STATUS "xvfb-run not found: viz picture tests run only with a display")
  endif()
  add_test(NAME viz_no_display COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY
    $<TARGET_FILE:viz_tests> --gtest_filter=NoDisplay*)
endif()
# End-to-end suites need several modules.
file(GLOB e2e_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*_test.cpp)
if(e2e_sources)
  add_executable(e2e_tests ${e2e_sources})
  target_link_libraries(e2e_tests PRIVATE vpsim_api vpsim_workloads vpsim_analysis
    vpsim_tool_lib GTest::gtest GTest::gtest_main)
  target_include_directories(e2e_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(e2e_tests PRIVATE
    VPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VPSIM_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
  vpsim_target_defaults(e2e_tests)
  gtest_discover_tests(e2e_tests DISCOVERY_TIMEOUT 60)
endif()
# The Mesa oracle (tests/oracle): OSMesa's fixed-function pipeline against
# vpsim's float32 path. Without OSMesa the test builds and reports itself
# skipped, saying why.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
add_executable(oracle_tests ${CMAKE_CURRENT_SOURCE_DIR}/oracle/mesa_oracle_test.cpp)
target_link_libraries(oracle_tests PRIVATE vpsim_api GTest::gtest GTest::gtest_main)
target_include_directories(oracle_tests PRIVATE ${PROJECT_SOURCE_DIR})
if(OSMESA_FOUND)
  target_link_libraries(oracle_tests PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(oracle_tests PRIVATE VPSIM_HAVE_OSMESA=1)
else()
  message(STATUS "OSMesa not found: the Mesa oracle test will be skipped")
  target_compile_definitions(oracle_tests PRIVATE VPSIM_HAVE_OSMESA=0)
endif()
vpsim_target_defaults(oracle_tests)
gtest_discover_tests(oracle_tests DISCOVERY_TIMEOUT 60)
# `vpsim report` (report/): the in-process --small page and its options, and
# the command itself as CI runs it.
vpsim_test_suite(report vpsim_report)
add_test(NAME vpsim_report_small
  COMMAND vpsim report --small --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/vpsim-report-small)
set_tests_properties(vpsim_report_small PROPERTIES ENVIRONMENT "VPSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# `vpsim sweep` on the CI spec: 2 MPI ranks against one process byte for
# byte, and resuming after the --stop-after test hook (with and without MPI).
if(TARGET vpsim AND MPIEXEC_EXECUTABLE)
  add_test(NAME sweep_mpi_and_resume
    COMMAND ${CMAKE_COMMAND} -DVPSIM=$<TARGET_FILE:vpsim>
      -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DSPEC=${PROJECT_SOURCE_DIR}/sweeps/ci.yaml
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sweep_mpi_and_resume
      -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep/mpi_sweep_test.cmake)
  # CI runs as root, which OpenMPI refuses without these.
  set(sweep_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
  if(VPSIM_SANITIZE)
    # OpenMPI never frees some of what MPI_Init allocates (libmpi's
    # ompi_op_base_op_select and its plugins), so LeakSanitizer fails every
    # rank at exit; vpsim's own leaks are caught by sweep_tests, which run
    # the same sweeps in process without MPI.
    list(APPEND sweep_mpi_env ASAN_OPTIONS=detect_leaks=0)
  endif()
  set_tests_properties(sweep_mpi_and_resume PROPERTIES ENVIRONMENT "${sweep_mpi_env}"
    TIMEOUT 300)
endif()
# The throughput-model fits (fit/): the bunny fit measures its data with the
# tools' vpsim::Run.
vpsim_test_suite(fit vpsim_fit)
if(TARGET fit_tests)
  target_link_libraries(fit_tests PRIVATE vpsim_tool_lib)
endif()
