# Compiler flags for every faultbench target.
#
# Determinism: -ffp-contract=off forbids fused multiply-adds that the compiler
# could otherwise choose differently per build; no CPU-specific tuning and no
# fast-math relaxations. Bullet's float64 .so is plain SSE2 code.
add_compile_options(-ffp-contract=off)

# No path of the building machine in the built code: __FILE__ (in FB_CHECK's
# messages) names files relative to the source tree, so an installed build
# does not carry the source tree's absolute path (ci/relocation-check checks
# it). Debug information keeps absolute paths, for debuggers.
add_compile_options(-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=)

# The same flag for code that uses faultbench from outside this build (a
# controller plugin, a test program): every faultbench library links this
# target PUBLIC, and it is exported as faultbench::determinism.
add_library(faultbench_determinism INTERFACE)
add_library(faultbench::determinism ALIAS faultbench_determinism)
set_target_properties(faultbench_determinism PROPERTIES EXPORT_NAME determinism)
target_compile_options(faultbench_determinism INTERFACE -ffp-contract=off)

add_library(faultbench_warnings INTERFACE)
target_compile_options(faultbench_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Wunused -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(FAULTBENCH_WERROR)
  target_compile_options(faultbench_warnings INTERFACE -Werror)
endif()
