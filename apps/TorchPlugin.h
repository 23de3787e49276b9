#pragma once
// Loads libnavbench_torch.so (apps/TorchEntry.h) from the directory of the
// running navbench executable, once, on first use.
#include "apps/TorchEntry.h"

namespace navbench::app {

/// The plugin's entry points. Throws navbench::Error when navbench was built
/// without libtorch or the plugin cannot be loaded (naming the file and
/// the loader's message).
const TorchEntryPoints& torchPlugin();

}  // namespace navbench::app
