#include "faultbench/faults/stripped_head.h"

#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

void StrippedHead::Fire(FaultContext& ctx) {
  ctx.cell.StripHead();
  ctx.cell.DisengageRecess();
  StartSlip(ctx, params_.cam_out_force_n * LateralDirection(params_.direction_deg));
}

FaultType StrippedHeadType() {
  const StrippedHeadParams d;
  FaultType t;
  t.type = "stripped_head";
  t.summary = "the head recess strips: no more torque, and the bit cams out sideways";
  t.params = {
      {"cam_out_force_n", FaultParamSpec::Kind::kNumber, "N", d.cam_out_force_n,
       Interval::Closed(0.0, 100.0), "lateral cam-out push of the head on the bit tip"},
  };
  for (FaultParamSpec& spec : LateralSlipSpecs(d.direction_deg, d.max_push_s)) {
    t.params.push_back(std::move(spec));
  }
  t.factory = [specs = t.params](const Trigger& trigger, const nlohmann::json& params,
                                 const std::string& where) -> std::unique_ptr<FaultInjector> {
    const FaultParamValues v = ValidateParams(params, specs, where);
    StrippedHeadParams p;
    p.cam_out_force_n = v.Number("cam_out_force_n");
    p.direction_deg = v.Number("direction_deg");
    p.max_push_s = v.Number("max_push_s");
    return std::make_unique<StrippedHead>(trigger, p);
  };
  return t;
}

}  // namespace faultbench
