#include "apps/TorchPlugin.h"

#include "apps/Plugin.h"
#include "core/Error.h"

#include <mutex>

namespace navbench::app {

const TorchEntryPoints& torchPlugin() {
  static const TorchEntryPoints* table = nullptr;
  static std::string error;
  static std::once_flag once;
  std::call_once(once, [] {
    using Entry = const TorchEntryPoints* (*)();
    const auto entry = reinterpret_cast<Entry>(pluginEntry(
        "libnavbench_torch.so", "navbench_torch_entry_points",
        "libtorch: install libtorch-dev (scripts/install-deps.sh) and rebuild", error));
    if (!entry) return;
    table = entry();
    if (!table || table->version != kTorchEntryPointsVersion) {
      error = "libnavbench_torch.so is from another navbench build (entry table version mismatch): rebuild";
      table = nullptr;
    }
  });
  if (!table) fail("{}", error);
  return *table;
}

}  // namespace navbench::app
