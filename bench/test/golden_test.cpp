// Placeholder: filled by the CI-gate work (issue 5).
#include "faultbench/golden.h"

#include <gtest/gtest.h>
