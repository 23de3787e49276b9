// metrics sees core only.

#include "core/Error.h"
#include <vector>
#include "sim/Scene.h"
// #include "nav/Geodesic.h" is a comment, not an include.
#include "Local.h"
