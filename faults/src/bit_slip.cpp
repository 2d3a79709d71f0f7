#include "faultbench/faults/bit_slip.h"

#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

void BitSlip::Fire(FaultContext& ctx) {
  ctx.cell.DisengageRecess();
  StartSlip(ctx, params_.force_n * LateralDirection(params_.direction_deg));
}

FaultType BitSlipType() {
  return LateralSlipType<BitSlip>(
      "bit_slip", "the bit slides sideways off an intact head", &BitSlipParams::force_n,
      {"force_n", FaultParamSpec::Kind::kNumber, "N", {}, Interval::OpenClosed(0.0, 100.0),
       "lateral push of the head on the bit tip"});
}

}  // namespace faultbench
