// Fault "stripped_head": the Phillips recess fails under the bit. The head no
// longer transmits torque, the recess no longer centres the bit, and the
// bit cams out sideways.
#pragma once

#include "faultbench/faults/fault_params.h"
#include "faultbench/faults/lateral_slip.h"

namespace faultbench {

struct StrippedHeadParams {
  /// Lateral cam-out push of the head on the bit tip, N, in [0, 100].
  double cam_out_force_n = 10.0;
  /// Its direction in the base x-y plane from +x towards +y, deg, [-180, 180].
  double direction_deg = 0.0;
  /// The push is released at the latest this long after firing, s, (0, 10].
  double max_push_s = 1.0;
};

/// Fire: StripHead(), DisengageRecess(), SetSlipForce(F·dir). Continue:
/// clears the slip force once the tip is off the head or after max_push_s.
/// Typical trigger: a screw rise (the recess strips while unscrewing).
class StrippedHead final : public LateralSlipFault {
 public:
  StrippedHead(const Trigger& trigger, const StrippedHeadParams& params)
      : LateralSlipFault(trigger, params.max_push_s), params_(params) {}
  std::string type() const override { return "stripped_head"; }
  const StrippedHeadParams& params() const { return params_; }

 protected:
  void Fire(FaultContext& ctx) override;

 private:
  StrippedHeadParams params_;
};

FaultType StrippedHeadType();

}  // namespace faultbench
