#include "faultbench/golden.h"
