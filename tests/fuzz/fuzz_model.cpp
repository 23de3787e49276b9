// Trained models: model.json manifests and weight files, as `eval --agent
// feudalnav|bc_gru|nrns|ddppo` loads them. A scratch copy of the shipped models (links
// to their files) has one file replaced by the input.
// Input: one byte (which file, modulo kFiles), then the file.
#include "agents/bc/BcConfig.h"
#include "agents/ddppo/DdppoConfig.h"
#include "agents/feudalnav/FeudalNavAgent.h"
#include "agents/nrns/NrnsConfig.h"
#include "fuzz/FuzzSupport.h"

namespace {

namespace fs = std::filesystem;
using namespace navbench;

constexpr const char* kFiles[] = {
    "feudalnav-cpu/model.json",         "feudalnav-cpu/hlm/model.json",      "feudalnav-cpu/waynet-H-rgbd-m/model.json",
    "feudalnav-cpu/worker-cl/model.json", "feudalnav-cpu/hlm/imitator.pt",       "feudalnav-cpu/worker-cl/worker.pt",
    "bc_gru-cpu/model.json",            "nrns-cpu/model.json",                "ddppo-cpu/model.json",
    "ddppo-cpu/policy.pt",
};
constexpr size_t kFileCount = sizeof(kFiles) / sizeof(kFiles[0]);

/// scratch/models: the shipped model directories, every file a link.
const fs::path& models() {
  static const fs::path dir = [] {
    const fs::path out = fuzz::scratchDir() / "models";
    const fs::path src = NAVBENCH_SOURCE_DIR "/models";
    for (const char* model : {"feudalnav-cpu", "bc_gru-cpu", "nrns-cpu", "ddppo-cpu"})
      for (const auto& e : fs::recursive_directory_iterator(src / model)) {
        const fs::path to = out / fs::relative(e.path(), src);
        if (e.is_directory()) {
          fs::create_directories(to);
        } else {
          fs::create_directories(to.parent_path());
          fs::create_symlink(e.path(), to);
        }
      }
    return out;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const size_t k = data[0] % kFileCount;
  const fs::path file = models() / kFiles[k];
  const fs::path original = fs::read_symlink(file);
  fs::remove(file);
  fuzz::writeBytes(file, data + 1, size - 1);
  fuzz::refuseOnlyWithNavbenchError([&] {
    if (std::string(kFiles[k]).rfind("bc_gru-cpu/", 0) == 0) {
      bc::BcOptions o;
      o.model = (models() / "bc_gru-cpu/model.json").string();
      bc::loadBcModel(o);
    } else if (std::string(kFiles[k]).rfind("ddppo-cpu/", 0) == 0) {
      ddppo::DdppoOptions o;
      o.model = (models() / "ddppo-cpu/model.json").string();
      ddppo::loadDdppoModel(o);
    } else if (std::string(kFiles[k]).rfind("nrns-cpu/", 0) == 0) {
      nrns::NrnsOptions o;
      o.model = (models() / "nrns-cpu/model.json").string();
      nrns::loadNrnsModel(o);
    } else {
      feudalnav::FeudalNavOptions o;
      o.model = (models() / "feudalnav-cpu/model.json").string();
      feudalnav::loadFeudalNavModel(o);
    }
  });
  fs::remove(file);
  fs::create_symlink(original, file);
  return 0;
}
