#pragma once
// Draws navigable space on top-down maps: `scenes topdown` shows it, and
// trajectory pictures use it as their background.
#include "nav/NavigableSpace.h"
#include "scenes/TopDown.h"

namespace navbench::eval {

/// Tints the map's pixels by the island of the navigable cell under them, on
/// the level whose height is closest to map.floor_y: the largest island green,
/// the others in distinct hues. Returns the number of islands drawn.
int overlayNavigable(scenes::TopDownMap& map, const nav::NavigableSpace& space);

}  // namespace navbench::eval
