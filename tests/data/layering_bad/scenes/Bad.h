#pragma once
// scenes must not see nav.
#include "nav/Geodesic.h"
