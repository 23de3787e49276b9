#pragma once
// Draws navigable space on top-down maps: `scenes topdown` shows it, and
// trajectory pictures use it as their background.
#include "episodes/NavigableSpace.h"
#include "scenes/TopDown.h"

namespace navbench::app {

/// Tints the map's pixels by the island of the navigable cell under them, on
/// the level whose height is closest to map.floor_y: the largest island green,
/// the others in distinct hues. Returns the number of islands drawn.
int overlayNavigable(scenes::TopDownMap& map, const episodes::NavigableSpace& space);

}  // namespace navbench::app
