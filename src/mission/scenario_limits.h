// The scenario's ranges live in common (common/config_limits.h): the vehicle
// design's reader (common/vehicle_design.h) checks with them too.
#pragma once

#include "common/config_limits.h"
