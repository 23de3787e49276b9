#pragma once
// Plugins beside the navbench executable (libnavbench_torch.so,
// libnavbench_python_agents.so): loaded once, on first use, so commands that
// do not need them start without their libraries.
#include <string>

namespace navbench::app {

/// The entry-table function `symbol` of the plugin `file` in the directory of
/// the running executable, or null with `error` saying why (`missing` is the
/// message when the file is absent: the build left it out).
void* pluginEntry(const std::string& file, const char* symbol, const std::string& missing, std::string& error);

/// The entry table a plugin's `symbol` returns, or null with `error` saying
/// why: missing, unloadable, or from another build (its version field is not
/// `version`).
template <typename Table>
const Table* pluginTable(const std::string& file, const char* symbol, const std::string& missing, int version,
                         std::string& error) {
  using Entry = const Table* (*)();
  const auto entry = reinterpret_cast<Entry>(pluginEntry(file, symbol, missing, error));
  if (!entry) return nullptr;
  const Table* table = entry();
  if (table && table->version == version) return table;
  error = file + " is from another navbench build (entry table version mismatch): rebuild";
  return nullptr;
}

}  // namespace navbench::app
