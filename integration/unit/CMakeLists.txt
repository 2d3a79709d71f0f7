# Unit tier across libraries: facts kept in two libraries that the layer rule
# keeps apart, checked against each other (no physics world).
faultbench_add_test(registry_agreement_test TIER unit SOURCES registry_agreement_test.cpp
  LIBS faultbench::controllers faultbench::faults)
