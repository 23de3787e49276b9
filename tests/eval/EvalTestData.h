#pragma once
// The quick-preset data the eval_quick_data CTest fixture generates once
// (NAVBENCH_EVAL_DATA), shared by the evaluator tests.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <unistd.h>

namespace navbench::testing {

inline const std::filesystem::path kEvalData = NAVBENCH_EVAL_DATA;
inline const std::filesystem::path kEvalScenes = kEvalData / "scenes";

/// The finished quick dataset directory under kEvalData.
inline std::filesystem::path evalEpisodesDir() {
  for (const auto& e : std::filesystem::directory_iterator(kEvalData / "episodes")) {
    if (e.path().filename().string().rfind("quick-", 0) == 0 &&
        std::filesystem::exists(e.path() / "COMPLETE")) {
      return e.path();
    }
  }
  ADD_FAILURE() << "no quick dataset under " << kEvalData << " (run the eval_quick_data fixture)";
  return {};
}

/// An empty, not yet existing directory `name` under a per-process temp dir.
inline std::filesystem::path freshTestDir(const std::string& suite, const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("navbench_" + suite + "_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d.parent_path());
  return d;
}

}  // namespace navbench::testing
