#include "core/Split.h"

#include "core/Error.h"

#include <cstddef>
#include <string>

namespace navbench {

namespace {

constexpr std::string_view kPathTypeNames[] = {"straight", "curved"};
constexpr std::string_view kDifficultyNames[] = {"easy", "medium", "hard"};

template <typename Enum, std::size_t N>
Enum parseName(std::string_view name, const std::string_view (&names)[N], const char* what) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  std::string known;
  for (std::size_t i = 0; i < N; ++i) known += (i ? ", " : "") + std::string(names[i]);
  fail("unknown {} '{}' (expected one of: {})", what, name, known);
}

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
