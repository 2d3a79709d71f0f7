#include "faultbench/task/scenario.h"

#include "faultbench/common/error.h"
#include "faultbench/common/strict_json.h"

namespace faultbench {

void FaultRegistry::Register(const std::string& type, const std::string& summary,
                             Factory factory) {
  FB_CHECK(!factories_.count(type), "fault type '" << type << "' registered twice");
  order_.push_back(type);
  factories_[type] = {summary, std::move(factory)};
}

std::vector<std::string> FaultRegistry::Types() const { return order_; }

const std::string& FaultRegistry::Summary(const std::string& type) const {
  auto it = factories_.find(type);
  FB_CHECK(it != factories_.end(), "unknown fault type " << type);
  return it->second.first;
}

bool FaultRegistry::Has(const std::string& type) const { return factories_.count(type) > 0; }

std::unique_ptr<FaultInjector> FaultRegistry::Create(const FaultSpec& spec,
                                                     const std::string& where) const {
  auto it = factories_.find(spec.type);
  if (it == factories_.end()) {
    throw InputError(where + "/type = \"" + spec.type + "\": unknown fault type; known: " +
                     Join(order_));
  }
  return it->second.second(spec.trigger, spec.params, where);
}

}  // namespace faultbench
