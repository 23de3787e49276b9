// A built-in agent: core and sim only, not learn.
#include "sim/Pose.h"
#include "learn/Model.h"
