#include "learn/TorchThreads.h"

#include "core/Error.h"

#include <torch/torch.h>

#include <mutex>

namespace navbench::learn {

void configureTorchThreads(int per_worker) {
  if (per_worker < 1) fail("torch threads: need at least 1, got {}", per_worker);
  static std::once_flag once;
  // The inter-op pool can be sized only before its first use.
  std::call_once(once, [] { at::set_num_interop_threads(1); });
  torch::set_num_threads(per_worker);
}

int torchThreads() { return torch::get_num_threads(); }

}  // namespace navbench::learn
