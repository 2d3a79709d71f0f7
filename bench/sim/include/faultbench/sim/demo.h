// The `faultbench demo` job, a physics check without the unscrewing task:
// hold the drill above the workbench, then press the bit onto it with a
// Cartesian PD written for the demo, and record the trace.
#pragma once

#include "faultbench/sim/run_loop.h"

namespace faultbench {

struct DemoOptions {
  /// Simulated duration, s.
  double duration_s = 6.0;
  /// Start height of the bit tip above the workbench, m.
  double start_height_m = 0.005;
  /// Final reference depth below the bench surface, m (press force ≈
  /// K_demo·depth with the demo's 2000 N/m).
  double press_depth_m = 0.005;
  /// Physics steps per 1 ms control tick.
  int physics_substeps = 2;
};

/// The world of the demo: the Panda + drill with the workbench, the bit
/// `start_height_m` above it, pointing down.
WorldConfig DemoWorldConfig(const DemoOptions& options);

/// Runs the demo and returns its outcome (trace included).
RunOutcome RunDemo(const DemoOptions& options);

}  // namespace faultbench
