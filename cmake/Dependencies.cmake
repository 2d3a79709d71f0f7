# Every external dependency of faultbench is found here, and only here.
# All come from Debian packages installed by ci/install-deps.

find_package(PkgConfig REQUIRED)

# Bullet in double precision. Its CMake config uses relative paths, so it is
# taken from pkg-config as an IMPORTED target; the .pc file defines
# BT_USE_DOUBLE_PRECISION, without which the float headers would silently
# mismatch the float64 libraries' ABI.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
if(NOT BULLET_CFLAGS MATCHES "BT_USE_DOUBLE_PRECISION")
  message(FATAL_ERROR "bullet-float64.pc does not define BT_USE_DOUBLE_PRECISION")
endif()

# libseccomp: the system-call filter of each run's child (bench/run sandbox).
pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)

# OpenSSL's libcrypto: SHA-256 (faultbench::common sha256.h).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# urdfdom and orocos_kdl are linked (privately) by faultbench::model through
# ${urdfdom_LIBRARIES}/${orocos_kdl_LIBRARIES} and their *_INCLUDE_DIRS.

if(FAULTBENCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(FAULTBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
