// libnavbench_torch.so: the entry points of learn/TorchEntry.h.
#include "learn/TorchEntry.h"

extern "C" __attribute__((visibility("default"))) const navbench::learn::TorchEntryPoints*
navbench_torch_entry_points() {
  static const navbench::learn::TorchEntryPoints table{navbench::learn::kTorchEntryPointsVersion,
                                                       &navbench::learn::trainClickNet};
  return &table;
}
