// Demonstration files: a trajectory, or a set's manifest.json.
// Input: one byte (bit 0: the manifest, else a trajectory), then the file.
#include "demos/DemoGenerator.h"
#include "demos/Trajectory.h"
#include "fuzz/FuzzSupport.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace navbench;
  if (size < 1) return 0;
  const std::filesystem::path set = fuzz::scratchDir() / "set";
  std::filesystem::remove_all(set);
  if (data[0] & 1) {
    fuzz::writeBytes(set / "manifest.json", data + 1, size - 1);
    fuzz::refuseOnlyWithNavbenchError([&] {
      demos::demoFiles(set.string());
      demos::demoClickSize(set.string());
    });
  } else {
    const std::filesystem::path file = set / "traj_000000.json";
    fuzz::writeBytes(file, data + 1, size - 1);
    fuzz::refuseOnlyWithNavbenchError([&] {
      const demos::Trajectory t = demos::readTrajectory(file.string());
      // What reads back must write and read back the same.
      demos::writeTrajectory((set / "again.json").string(), t);
      if (demos::readTrajectory((set / "again.json").string()).decisions.size() != t.decisions.size()) std::abort();
    });
  }
  return 0;
}
