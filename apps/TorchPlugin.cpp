#include "apps/TorchPlugin.h"

#include "core/Error.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>

namespace navbench::app {

const TorchEntryPoints& torchPlugin() {
  static const TorchEntryPoints* table = nullptr;
  static std::string error;
  static std::once_flag once;
  std::call_once(once, [] {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::filesystem::path lib = (ec ? std::filesystem::path(".") : exe.parent_path()) / "libnavbench_torch.so";
    if (!std::filesystem::exists(lib)) {
      error = "this navbench was built without libtorch (no " + lib.string() +
              "): install libtorch-dev (scripts/install-deps.sh) and rebuild";
      return;
    }
    void* handle = ::dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      error = "cannot load " + lib.string() + ": " + ::dlerror();
      return;
    }
    using Entry = const TorchEntryPoints* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "navbench_torch_entry_points"));
    if (!entry) {
      error = lib.string() + " has no navbench_torch_entry_points";
      return;
    }
    table = entry();
    if (!table || table->version != kTorchEntryPointsVersion) {
      error = lib.string() + " is from another navbench build (entry table version mismatch): rebuild";
      table = nullptr;
    }
  });
  if (!table) fail("{}", error);
  return *table;
}

}  // namespace navbench::app
