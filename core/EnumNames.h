#pragma once
// Enums stored by name (files, CLI flags): the enum value is the index into a
// table of names.
#include "core/Error.h"

#include <cstddef>
#include <string>
#include <string_view>

namespace navbench {

/// The Enum whose name in `names` is `name`; throws navbench::Error naming
/// `what`, the bad value and the allowed ones otherwise.
template <typename Enum, std::size_t N>
Enum parseName(std::string_view name, const std::string_view (&names)[N], const char* what) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  std::string known;
  for (std::size_t i = 0; i < N; ++i) known += (i ? ", " : "") + std::string(names[i]);
  fail("unknown {} '{}' (expected one of: {})", what, name, known);
}

}  // namespace navbench
