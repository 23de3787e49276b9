#pragma once
// Plugins beside the navbench executable (libnavbench_torch.so,
// libnavbench_python_agents.so), found by the running executable's directory
// (apps/Plugins.h registers what they bring).
#include <string>

namespace navbench::app {

/// The exported function `symbol` of the plugin `file` in the directory of
/// the running executable, or null with `error` saying why (`missing` is the
/// message when the file is absent: the build left it out).
void* pluginEntry(const std::string& file, const char* symbol, const std::string& missing, std::string& error);

}  // namespace navbench::app
