#pragma once
// A public header of perception/: no nlohmann-json or yaml-cpp.
#include "core/Base.hpp"
#include <nlohmann/json.hpp>
