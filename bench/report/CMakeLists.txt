# faultbench::report — the compliance report of a finished output folder:
# the compact per-run plot file, the SVG plots, report.html, summary.md and
# the SHA-256 manifest with its verification. Reads files only; never runs
# or judges anything (the verdicts come from the gate, through summary.json).
faultbench_add_library(report
  SOURCES
    src/manifest.cpp
    src/plot_file.cpp
    src/report.cpp
    src/summary_reader.cpp
    src/svg.cpp
  PUBLIC faultbench::gate)
# The build's compile flags, printed on the cover as those of the program
# that rendered the report (summary.json does not record the run's flags).
string(TOUPPER "${CMAKE_BUILD_TYPE}" fb_report_config)
set(fb_report_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${fb_report_config}} -ffp-contract=off (${CMAKE_BUILD_TYPE})")
string(STRIP "${fb_report_flags}" fb_report_flags)
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/report_build_flags.h"
     CONTENT "#define FAULTBENCH_REPORT_BUILD_FLAGS \"@fb_report_flags@\"\n" @ONLY)
target_include_directories(faultbench_report PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()
