// Fault "broken_shaft": the screw's shaft is broken off inside the plate, so
// it is free after fewer turns than the planner expects (paper, section IV).
#pragma once

#include "faultbench/faults/fault_params.h"

namespace faultbench {

struct BrokenShaftParams {
  /// How much shorter than planned the screw is, mm, in [0, 25) (the default
  /// cell's planned length is 25 mm). Paper: 10 mm.
  double length_deficit_mm = 10.0;
};

/// Fire: cell.SetActualLength(planned length − deficit). Typical trigger:
/// time 0 (the screw is broken before the task starts).
class BrokenShaft final : public FaultInjector {
 public:
  BrokenShaft(const Trigger& trigger, const BrokenShaftParams& params)
      : FaultInjector(trigger), params_(params) {}
  std::string type() const override { return "broken_shaft"; }
  const BrokenShaftParams& params() const { return params_; }

 protected:
  /// Throws InternalError if the cell's planned length is not longer than
  /// the deficit (the range is checked against the default cell's 25 mm).
  void Fire(FaultContext& ctx) override;

 private:
  BrokenShaftParams params_;
};

/// Type name, summary, parameter table and factory.
FaultType BrokenShaftType();

}  // namespace faultbench
