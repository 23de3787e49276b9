#include "core/Split.h"

#include "core/EnumNames.h"
#include "core/Error.h"

#include <cstddef>
#include <string>

namespace navbench {

namespace {

constexpr std::string_view kPathTypeNames[] = {"straight", "curved"};
constexpr std::string_view kDifficultyNames[] = {"easy", "medium", "hard"};

}  // namespace

std::string_view pathTypeName(PathType type) { return kPathTypeNames[static_cast<int>(type)]; }
std::string_view difficultyName(Difficulty difficulty) {
  return kDifficultyNames[static_cast<int>(difficulty)];
}

PathType parsePathType(std::string_view name) {
  return parseName<PathType>(name, kPathTypeNames, "path type");
}
Difficulty parseDifficulty(std::string_view name) {
  return parseName<Difficulty>(name, kDifficultyNames, "difficulty");
}

}  // namespace navbench
