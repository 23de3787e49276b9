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
    table = pluginTable<TorchEntryPoints>("libnavbench_torch.so", "navbench_torch_entry_points",
                                          "libtorch: install libtorch-dev (scripts/install-deps.sh) and rebuild",
                                          kTorchEntryPointsVersion, error);
  });
  if (!table) fail("{}", error);
  return *table;
}

}  // namespace navbench::app
