#include "faultbench/task/fault.h"

#include "faultbench/task/unscrew_task.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

bool TriggerHolds(const Trigger& trigger, const FaultContext& ctx) {
  switch (trigger.kind) {
    case Trigger::Kind::kTime:
      return ctx.time_s >= trigger.time_s;
    case Trigger::Kind::kPhase:
      return ctx.task.phase() == trigger.phase && ctx.time_s - ctx.phase_start_s >= trigger.delay_s;
    case Trigger::Kind::kScrewRise:
      return ctx.cell.screw().rise_m >= trigger.rise_m;
  }
  return false;
}

}  // namespace faultbench
