# Compiler flags for every faultbench target.
#
# Determinism: -ffp-contract=off forbids fused multiply-adds that the compiler
# could otherwise choose differently per build; no CPU-specific tuning and no
# fast-math relaxations (BULLET-NOTES §5). Bullet's float64 .so is plain SSE2 code.
add_compile_options(-ffp-contract=off)

add_library(faultbench_warnings INTERFACE)
target_compile_options(faultbench_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Wunused -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(FAULTBENCH_WERROR)
  target_compile_options(faultbench_warnings INTERFACE -Werror)
endif()
