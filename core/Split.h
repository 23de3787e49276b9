#pragma once
// The vocabulary of NRNS's dataset splits, shared by episodes and their
// records: path type x difficulty, and the lower-case names used for both in
// episode files, run logs, tables and on the CLI.
#include <string_view>

namespace navbench {

/// NRNS path type of an episode: straight iff geodesic/euclidean < 1.2 and the
/// start-to-goal heading difference <= 35 degrees, otherwise curved.
enum class PathType { Straight = 0, Curved = 1 };

/// NRNS difficulty by geodesic distance: easy [1.5, 3), medium [3, 5), hard [5, 10] m.
enum class Difficulty { Easy = 0, Medium = 1, Hard = 2 };

/// Every path type, straight first.
inline constexpr PathType kPathTypes[] = {PathType::Straight, PathType::Curved};
/// Every difficulty, easy first.
inline constexpr Difficulty kDifficulties[] = {Difficulty::Easy, Difficulty::Medium, Difficulty::Hard};

/// "straight", "curved".
std::string_view pathTypeName(PathType type);
/// "easy", "medium", "hard".
std::string_view difficultyName(Difficulty difficulty);

/// Inverse of pathTypeName; throws navbench::Error naming the value and the allowed ones.
PathType parsePathType(std::string_view name);
/// Inverse of difficultyName; throws navbench::Error naming the value and the allowed ones.
Difficulty parseDifficulty(std::string_view name);

}  // namespace navbench
