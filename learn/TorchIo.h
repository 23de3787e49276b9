#pragma once
// Small file helpers the learned models' torch code shares: modules saved
// and loaded atomically with errors naming the file, float arrays, JSON (the
// core reader: file and position in every error), and a progress line.
#include <nlohmann/json.hpp>
#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <vector>

namespace navbench::learn {

using Clock = std::chrono::steady_clock;
inline double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Writes `m`'s parameters and buffers to `path` (via PATH.tmp, renamed).
void saveModule(torch::nn::Module& m, const std::filesystem::path& path);
/// Loads them back; navbench::Error naming the file when missing or unreadable.
void loadModule(torch::nn::Module& m, const std::filesystem::path& path);
/// A training checkpoint's tensors: `m`, `optimizer` and torch's default CPU
/// generator, in one archive at `path` (keys model, optimizer, torch_rng).
void saveTrainingArchive(const std::filesystem::path& path, torch::nn::Module& m, torch::optim::Optimizer& optimizer);
/// Restores all three; navbench::Error naming the file when it cannot.
void loadTrainingArchive(const std::filesystem::path& path, torch::nn::Module& m, torch::optim::Optimizer& optimizer);
/// A JSON file; navbench::Error naming it when missing or malformed.
nlohmann::json readJson(const std::filesystem::path& path);
/// Raw float32 arrays (native byte order), written atomically.
void writeFloats(const std::filesystem::path& path, const std::vector<float>& v);
/// Exactly `count` floats, else navbench::Error naming the file.
std::vector<float> readFloats(const std::filesystem::path& path, size_t count);
/// The settings of `mine` that differ from `paper` (same keys), each as
/// {"paper": ..., "here": ...}; `name_key` (the preset's name) is skipped.
nlohmann::json deviationsFromPaper(const nlohmann::json& paper, const nlohmann::json& mine, const char* name_key);
/// "STAGE: done/total rate/s ETA" on stderr: redrawn on a terminal, every
/// 10 s otherwise; the last call (done == total) ends the line.
void stageProgress(const char* stage, size_t done, size_t total, Clock::time_point t0);

}  // namespace navbench::learn
