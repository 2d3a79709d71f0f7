#include "faultbench/faults/stripped_head.h"

#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

void StrippedHead::Fire(FaultContext& ctx) {
  ctx.cell.StripHead();
  ctx.cell.DisengageRecess();
  StartSlip(ctx, params_.cam_out_force_n * LateralDirection(params_.direction_deg));
}

FaultType StrippedHeadType() {
  return LateralSlipType<StrippedHead>(
      "stripped_head", "the head recess strips: no more torque, and the bit cams out sideways",
      &StrippedHeadParams::cam_out_force_n,
      {"cam_out_force_n", FaultParamSpec::Kind::kNumber, "N", {}, Interval::Closed(0.0, 100.0),
       "lateral cam-out push of the head on the bit tip"});
}

}  // namespace faultbench
