#include "apps/Plugin.h"

#include <dlfcn.h>

#include <filesystem>

namespace navbench::app {

void* pluginEntry(const std::string& file, const char* symbol, const std::string& missing, std::string& error) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path lib = (ec ? std::filesystem::path(".") : exe.parent_path()) / file;
  if (!std::filesystem::exists(lib)) {
    error = "this navbench was built without " + missing + " (no " + lib.string() + ")";
    return nullptr;
  }
  void* handle = ::dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    error = "cannot load " + lib.string() + ": " + ::dlerror();
    return nullptr;
  }
  void* entry = ::dlsym(handle, symbol);
  if (!entry) error = lib.string() + " has no " + symbol;
  return entry;
}

}  // namespace navbench::app
