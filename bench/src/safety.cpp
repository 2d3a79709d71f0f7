#include "faultbench/safety.h"
