#include "faultbench/bit_slip.h"

#include "faultbench/unscrewing_cell.h"

namespace faultbench {

void BitSlip::Fire(FaultContext& ctx) {
  ctx.cell.DisengageRecess();
  StartSlip(ctx, params_.force_n * LateralDirection(params_.direction_deg));
}

FaultType BitSlipType() {
  const BitSlipParams d;
  FaultType t;
  t.type = "bit_slip";
  t.summary = "the bit slides sideways off an intact head";
  t.params = {
      {"force_n", FaultParamSpec::Kind::kNumber, "N", d.force_n, Interval::OpenClosed(0.0, 100.0),
       "lateral push of the head on the bit tip"},
      {"direction_deg", FaultParamSpec::Kind::kNumber, "deg", d.direction_deg,
       Interval::Closed(-180.0, 180.0), "push direction in the base x-y plane from +x"},
      {"max_push_s", FaultParamSpec::Kind::kNumber, "s", d.max_push_s, Interval::OpenClosed(0.0, 10.0),
       "the push ends at the latest this long after firing"},
  };
  t.factory = [specs = t.params](const Trigger& trigger, const nlohmann::json& params,
                                 const std::string& where) -> std::unique_ptr<FaultInjector> {
    const FaultParamValues v = ValidateParams(params, specs, where);
    BitSlipParams p;
    p.force_n = v.Number("force_n");
    p.direction_deg = v.Number("direction_deg");
    p.max_push_s = v.Number("max_push_s");
    return std::make_unique<BitSlip>(trigger, p);
  };
  return t;
}

}  // namespace faultbench
