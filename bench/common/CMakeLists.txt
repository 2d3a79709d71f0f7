# faultbench::common — errors, checked file output, number formatting,
# SHA-256 (OpenSSL libcrypto), data paths, the strict JSON reader, the trace
# table and the plain records shared by the simulation and the gate.
faultbench_add_library(common
  SOURCES
    src/data_paths.cpp
    src/error.cpp
    src/file_io.cpp
    src/format.cpp
    src/golden_tolerance_shape.cpp
    src/large_buffer.cpp
    src/limit_violation.cpp
    src/sha256.cpp
    src/strict_json.cpp
    src/trace.cpp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto)

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()
