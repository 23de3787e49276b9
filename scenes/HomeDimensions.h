#pragma once
// Internal to scenes/ (the home generator): the lengths every generator stage
// agrees on, so the floor plan, the meshes and the furniture line up.
#include <cmath>

namespace navbench::scenes {

/// Half the thickness of an interior wall (walls are 0.1 m thick), meters.
inline constexpr float kHalfWall = 0.05f;

/// Rounds `v` (meters) to the 5 cm grid that plans, pieces and frames use.
inline float snapToGrid(float v) { return std::round(v * 20.0f) / 20.0f; }

}  // namespace navbench::scenes
