// Fault "human_push": a person pushes the drill housing (paper, section IV:
// the human pushes the arm away in the interaction phase). The body part is
// the cell's HandBody with the mechanics of the case's body region for
// channel "human", driven by the HandPush arm law (channel "human").
#pragma once

#include <Eigen/Core>

#include "faultbench/faults/fault_params.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

/// Fire: cell.StartPush(push) with the direction normalised. Typical
/// trigger: phase "interaction" with a delay. Defaults (HandPush): direction
/// [0, 0.6, 0.8] (sideways and up, base frame), unloaded arm speed 0.2 m/s,
/// hold after 0.34 m (paper), push force capped at 60 N (what a person
/// applies by hand; below the ISO/TS 15066 hands/fingers quasi-static limit
/// of 140 N), hold 0.5 s, release at 1 m/s.
class HumanPush final : public FaultInjector {
 public:
  /// `push.direction` must be a unit vector.
  HumanPush(const Trigger& trigger, const HandPush& push) : FaultInjector(trigger), push_(push) {}
  std::string type() const override { return "human_push"; }
  const HandPush& push() const { return push_; }

 protected:
  void Fire(FaultContext& ctx) override;

 private:
  HandPush push_;
};

FaultType HumanPushType();

}  // namespace faultbench
