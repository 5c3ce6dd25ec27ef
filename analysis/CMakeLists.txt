# analysis: the double-precision reference pipeline (GLM), error metrics and
# the image-space error.
vpsim_module(vpsim_analysis DEPS vpsim_core glm::glm PRIVATE_DEPS ${CMAKE_DL_LIBS})
# The image-space error rasterises with OSMesa, loaded at run time with
# dlopen (analysis/osmesa_rasteriser.h says why it is not linked): only its
# headers are needed to build; without them the error is reported unavailable.
include(CheckIncludeFileCXX)
check_include_file_cxx(GL/osmesa.h VPSIM_HAVE_GL_OSMESA_H)
find_library(VPSIM_OSMESA_LIBRARY_PATH NAMES OSMesa)
if(VPSIM_HAVE_GL_OSMESA_H)
  target_compile_definitions(vpsim_analysis PRIVATE VPSIM_HAVE_OSMESA_HEADERS=1)
  if(VPSIM_OSMESA_LIBRARY_PATH)
    target_compile_definitions(vpsim_analysis PRIVATE
      VPSIM_OSMESA_LIBRARY="${VPSIM_OSMESA_LIBRARY_PATH}")
  endif()
else()
  message(STATUS "GL/osmesa.h not found: image-space error will be reported unavailable")
  target_compile_definitions(vpsim_analysis PRIVATE VPSIM_HAVE_OSMESA_HEADERS=0)
endif()
