# report: `vpsim report`, the page that reproduces the paper's tables and
# figures from in-process runs (report/README.md).
file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vpsim_report STATIC ${report_sources})
target_include_directories(vpsim_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vpsim_report PUBLIC vpsim_tool_lib)
target_compile_definitions(vpsim_report PRIVATE VPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vpsim_target_defaults(vpsim_report)
target_link_libraries(vpsim PRIVATE vpsim_report)
