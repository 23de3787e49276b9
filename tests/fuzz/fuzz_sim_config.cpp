// Sim configs (YAML) as `eval --sim-config FILE` reads them: sliding, actuation
// noise and pose noise. Input: the file.
#include "eval/SimSettings.h"
#include "fuzz/FuzzSupport.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace navbench;
  const std::filesystem::path file = fuzz::scratchDir() / "sim.yaml";
  fuzz::writeBytes(file, data, size);
  fuzz::refuseOnlyWithNavbenchError([&] {
    const eval::SimSettings s = eval::readSimSettings(file.string());
    (void)eval::simSettingsJson(s);
    (void)eval::simSettingsLabel(s);
  });
  return 0;
}
