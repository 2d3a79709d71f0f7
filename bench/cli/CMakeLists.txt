# The command-line tool: a thin main over the libraries; the one place that
# composes the bench with the built-in controllers and faults.
add_executable(faultbench main.cpp)
# Kept at build/<preset>/bench/faultbench, where the README and ci/ scripts call it.
set_target_properties(faultbench PROPERTIES EXPORT_NAME cli
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
target_link_libraries(faultbench PRIVATE faultbench::run faultbench::report faultbench::controllers
                      faultbench::faults CLI11::CLI11 faultbench_warnings)
# Provenance written into golden files and summaries.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                OUTPUT_VARIABLE FAULTBENCH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT FAULTBENCH_GIT_COMMIT)
  set(FAULTBENCH_GIT_COMMIT "unknown")
endif()
target_compile_definitions(faultbench PRIVATE
  FAULTBENCH_VERSION="${PROJECT_VERSION}"
  FAULTBENCH_GIT_COMMIT="${FAULTBENCH_GIT_COMMIT}"
  FAULTBENCH_BULLET_VERSION="${BULLET_VERSION}"
  FAULTBENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
