#pragma once

// core includes nothing of ours.
#include "sim/Pose.h"
