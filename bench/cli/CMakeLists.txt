# The command-line tool: a thin main over the libraries; the one place that
# composes the bench with the built-in controllers and faults.
add_executable(faultbench main.cpp)
# Kept at build/<preset>/bench/faultbench, where the README and ci/ scripts call it.
set_target_properties(faultbench PROPERTIES EXPORT_NAME cli
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
target_link_libraries(faultbench PRIVATE faultbench::run faultbench::report faultbench::controllers
                      faultbench::faults CLI11::CLI11 faultbench_warnings)
# Provenance written into golden files and summaries. The git commit is taken
# at build time, not configure time: the target below runs on every build and
# rewrites git_commit.cpp only when the commit changed.
set(FB_GIT_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(faultbench_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${FB_GIT_COMMIT_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${FB_GIT_COMMIT_CPP}
  COMMENT "git commit for the provenance"
  VERBATIM)
target_sources(faultbench PRIVATE ${FB_GIT_COMMIT_CPP})
target_include_directories(faultbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(faultbench faultbench_git_commit)
target_compile_definitions(faultbench PRIVATE
  FAULTBENCH_VERSION="${PROJECT_VERSION}"
  FAULTBENCH_BULLET_VERSION="${BULLET_VERSION}"
  FAULTBENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
