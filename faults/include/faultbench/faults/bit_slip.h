// Fault "bit_slip": the bit slides sideways off an intact head (the head
// stays sound; the screw can be re-engaged).
#pragma once

#include "faultbench/faults/fault_params.h"
#include "faultbench/faults/lateral_slip.h"

namespace faultbench {

struct BitSlipParams {
  /// Lateral push of the head on the bit tip, N, in (0, 100].
  double force_n = 15.0;
  /// Its direction in the base x-y plane from +x towards +y, deg, [-180, 180].
  double direction_deg = 0.0;
  /// The push is released at the latest this long after firing, s, (0, 10].
  double max_push_s = 1.0;
};

/// Fire: DisengageRecess(), SetSlipForce(force·dir). Continue: clears the
/// slip force once the tip is off the head or after max_push_s. Typical
/// trigger: a screw rise.
class BitSlip final : public LateralSlipFault {
 public:
  BitSlip(const Trigger& trigger, const BitSlipParams& params)
      : LateralSlipFault(trigger, params.max_push_s), params_(params) {}
  std::string type() const override { return "bit_slip"; }
  const BitSlipParams& params() const { return params_; }

 protected:
  void Fire(FaultContext& ctx) override;

 private:
  BitSlipParams params_;
};

FaultType BitSlipType();

}  // namespace faultbench
