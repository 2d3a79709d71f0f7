// Lists that live in different libraries must agree. The case loader
// (faults) cannot include the controller registry (controllers: the layer
// rule keeps the two apart), so the controller names a case may override
// are checked here against the registry, the one home of controller facts;
// faults/test/schema_test.cpp checks the same list against case.schema.json.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/faults/case_file.h"

namespace faultbench {
namespace {

std::vector<std::string> Sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(RegistryAgreement, CaseLoaderKnowsExactlyTheRegisteredControllers) {
  std::vector<std::string> registered;
  for (const BuiltinController& c : BuiltinControllers()) registered.push_back(c.name);
  ASSERT_FALSE(registered.empty());
  EXPECT_EQ(Sorted(OverridableControllerNames()), Sorted(registered));
  EXPECT_EQ(Sorted(BuiltinControllerNames()), Sorted(registered));
}

}  // namespace
}  // namespace faultbench
