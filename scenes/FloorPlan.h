#pragma once
// Internal to scenes/ (the home generator): the floor plan stage. Splits the
// outer rectangle into rooms, names them by kind and joins them by doors, so
// every later stage works from a finished HomeLayout plan.
#include "scenes/HomeGenerator.h"
#include "core/SeededRng.h"

namespace navbench::scenes {

/// Fills `layout`'s bounds, wall height, rooms (kind, name, footprint) and
/// doors from `rng`: a spanning tree of doors that reaches every room (halls
/// first, baths as leaves) plus up to three loop doors. `layout.seed` must be
/// set (it names the home in errors).
void planFloor(SeededRng& rng, HomeLayout& layout);

}  // namespace navbench::scenes
