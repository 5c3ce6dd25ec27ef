# examples: client programs of the driver API (C, vp.h only).
add_executable(orbit_client orbit_client.c)
set_target_properties(orbit_client PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_link_libraries(orbit_client PRIVATE vpsim_api m)
vpsim_target_defaults(orbit_client)
target_compile_options(orbit_client PRIVATE -Wshadow -Wconversion)
if(VPSIM_BUILD_TESTS)
  # Record the client, then replay its trace: the replay must see the errors
  # the client saw (none) and no difference.
  add_test(NAME orbit_client_record
    COMMAND orbit_client --frames 4 --trace ${CMAKE_CURRENT_BINARY_DIR}/orbit.vpt)
  set_tests_properties(orbit_client_record PROPERTIES FIXTURES_SETUP orbit_trace)
  add_test(NAME orbit_client_replay
    COMMAND vpsim replay ${CMAKE_CURRENT_BINARY_DIR}/orbit.vpt --chip wide-simd --out "")
  set_tests_properties(orbit_client_replay PROPERTIES FIXTURES_REQUIRED orbit_trace
    PASS_REGULAR_EXPRESSION "4 frames, 0 errors read by the client, 0 differing"
    ENVIRONMENT "VPSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
