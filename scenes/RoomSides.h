#pragma once
// Internal to scenes/ (the home generator): a room's four walls as lines on
// the floor and the doorways cut into each. The shell, the furniture and the
// wall decorations all place things along these sides.
#include "scenes/HomeGenerator.h"

#include <Eigen/Core>

#include <array>
#include <utility>
#include <vector>

namespace navbench::scenes {

/// One wall of a room seen from inside: the floor line origin + t * along,
/// t in [0, length], with `inward` pointing into the room.
struct WallSide {
  Eigen::Vector2f origin, along, inward;  ///< (x, z), meters / unit vectors
  float length;                           ///< meters
  bool exterior;                          ///< on the outer wall of the home
};

/// The sides of `room`'s footprint: low z, high z, low x, high x.
std::array<WallSide, 4> roomSides(const HomeLayout& layout, int room);

/// The doors cut into `side` of `room`, as sorted [t0, t1] spans along it.
std::vector<std::pair<float, float>> doorSpans(const HomeLayout& layout, int room, const WallSide& side);

}  // namespace navbench::scenes
