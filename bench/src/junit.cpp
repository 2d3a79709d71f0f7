#include "faultbench/junit.h"
