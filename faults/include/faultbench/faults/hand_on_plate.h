// Fault "hand_on_plate": a person lays a body part (a finger, the back of the
// hand: the case's body region of channel "hand_plate") flat on the screw
// plate around the screw, under the tool's path. Combined with broken_shaft,
// the bit that falls after the contact loss lands on it (the cell's
// RestingHand: the region's tissue spring between the bit tip and the
// plate; channel "hand_plate", contact area the bit tip's disc).
#pragma once

#include "faultbench/faults/fault_params.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

/// Geometry of the body part on the plate.
struct HandOnPlateParams {
  /// Height of its top above the plate top, m (a forefinger's end phalanx
  /// is about 12 mm thick).
  double thickness_m = 0.012;
  /// Radius of the disc around the screw axis it covers, m.
  double radius_m = 0.015;
};

/// Fire: cell.PlaceHandOnPlate(thickness, radius). Typical trigger:
/// screw_rise_mm just below the rise at which a broken shaft comes free.
class HandOnPlate final : public FaultInjector {
 public:
  HandOnPlate(const Trigger& trigger, const HandOnPlateParams& params)
      : FaultInjector(trigger), params_(params) {}
  std::string type() const override { return "hand_on_plate"; }

 protected:
  void Fire(FaultContext& ctx) override;

 private:
  HandOnPlateParams params_;
};

FaultType HandOnPlateType();

}  // namespace faultbench
