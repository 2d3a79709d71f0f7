// Placeholder: filled by the CI-gate work (issue 5).
#include "faultbench/junit.h"

#include <gtest/gtest.h>
