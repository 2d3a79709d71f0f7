#include "faultbench/faults/bit_slip.h"

#include "faultbench/task/unscrewing_cell.h"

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
  };
  for (FaultParamSpec& spec : LateralSlipSpecs(d.direction_deg, d.max_push_s)) {
    t.params.push_back(std::move(spec));
  }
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
