// libnavbench_torch.so: the entry points of apps/TorchEntry.h.
#include "apps/TorchEntry.h"

extern "C" __attribute__((visibility("default"))) const navbench::app::TorchEntryPoints*
navbench_torch_entry_points() {
  static const navbench::app::TorchEntryPoints table{
      navbench::app::kTorchEntryPointsVersion, &navbench::learn::trainClickNet, &navbench::feudalnav::trainHlm,
      &navbench::feudalnav::loadLatentEncoder, &navbench::feudalnav::loadIsomapImitator,
      &navbench::feudalnav::trainWayNet,       &navbench::feudalnav::trainWorker,
      &navbench::feudalnav::loadFeudalNavModel, &navbench::bc::trainBc,
      &navbench::bc::loadBcModel};
  return &table;
}
