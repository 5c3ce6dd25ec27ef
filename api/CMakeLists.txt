# api: the public C driver API (include/vpsim/vp.h) and its state machine.
vpsim_module(vpsim_api DEPS vpsim_driver vpsim_core)
if(TARGET vpsim_api)
  target_include_directories(vpsim_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
endif()
