#pragma once
// Loads libnavbench_torch.so (learn/TorchEntry.h) from the directory of the
// running navbench executable, once, on first use.
#include "learn/TorchEntry.h"

namespace navbench::app {

/// The plugin's entry points. Throws navbench::Error when navbench was built
/// without libtorch or the plugin cannot be loaded (naming the file and
/// the loader's message).
const learn::TorchEntryPoints& torchPlugin();

}  // namespace navbench::app
