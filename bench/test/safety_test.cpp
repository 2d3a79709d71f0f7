// Placeholder: filled by the CI-gate work (issue 5).
#include "faultbench/safety.h"

#include <gtest/gtest.h>
