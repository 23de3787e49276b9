// File helpers of the learned models' torch code (TorchIo.h).
#include "learn/TorchIo.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Json.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/serialize.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <mutex>

namespace navbench::learn {

namespace fs = std::filesystem;

void saveModule(torch::nn::Module& m, const fs::path& path) {
  writeFileAtomicWith(path.string(), [&](const std::string& tmp) {
    try {
      torch::serialize::OutputArchive archive;
      m.save(archive);
      archive.save_to(tmp);
    } catch (const c10::Error& e) {
      fail("cannot write '{}': {}", path.string(), e.what_without_backtrace());
    }
  });
}

void saveTrainingArchive(const fs::path& path, torch::nn::Module& m, torch::optim::Optimizer& optimizer) {
  try {
    torch::serialize::OutputArchive archive, model, opt;
    m.save(model);
    optimizer.save(opt);
    archive.write("model", model);
    archive.write("optimizer", opt);
    archive.write("torch_rng", at::detail::getDefaultCPUGenerator().get_state());
    archive.save_to(path.string());
  } catch (const c10::Error& e) {
    fail("cannot write the checkpoint '{}': {}", path.string(), e.what_without_backtrace());
  }
}

void loadTrainingArchive(const fs::path& path, torch::nn::Module& m, torch::optim::Optimizer& optimizer) {
  try {
    torch::serialize::InputArchive archive, model, opt;
    archive.load_from(path.string());
    archive.read("model", model);
    archive.read("optimizer", opt);
    m.load(model);
    optimizer.load(opt);
    torch::Tensor rng;
    archive.read("torch_rng", rng);
    at::Generator generator = at::detail::getDefaultCPUGenerator();  // a handle to the default
    std::lock_guard<std::mutex> lock(generator.mutex());
    generator.set_state(rng);
  } catch (const c10::Error& e) {
    fail("'{}': cannot load the checkpoint: {}", path.string(), e.what_without_backtrace());
  }
}

void loadModule(torch::nn::Module& m, const fs::path& path) {
  if (!fs::exists(path)) fail("'{}' is missing: train the model first (navbench train hlm or train feudalnav)", path.string());
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path.string());
    m.load(archive);
  } catch (const c10::Error& e) {
    fail("'{}': cannot load it: {}", path.string(), e.what_without_backtrace());
  }
}

nlohmann::json readJson(const fs::path& path) { return readJsonFile(path.string()).json(); }

void writeFloats(const fs::path& path, const std::vector<float>& v) {
  writeFileAtomicWith(path.string(), [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(float)));
    if (!out) fail("cannot write '{}'", tmp);
  });
}

std::vector<float> readFloats(const fs::path& path, size_t count) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read '{}'", path.string());
  std::vector<float> v(count);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * sizeof(float)));
  if (static_cast<size_t>(in.gcount()) != count * sizeof(float) || in.peek() != EOF)
    fail("'{}' does not hold {} floats", path.string(), count);
  return v;
}

void stageProgress(const char* stage, size_t done, size_t total, Clock::time_point t0) {
  static Clock::time_point last;
  const bool end = done == total;
  if (!end && Clock::now() - last < std::chrono::seconds(isatty(fileno(stderr)) ? 0 : 10)) return;
  last = Clock::now();
  const double s = secondsSince(t0), rate = s > 0 ? static_cast<double>(done) / s : 0.0;
  std::fprintf(stderr, "%s%s: %zu/%zu %.1f/s ETA %.0fs%s", isatty(fileno(stderr)) ? "\r\033[K" : "", stage, done,
               total, rate, rate > 0 ? static_cast<double>(total - done) / rate : 0.0,
               end || !isatty(fileno(stderr)) ? "\n" : "");
  std::fflush(stderr);
}

nlohmann::json deviationsFromPaper(const nlohmann::json& paper, const nlohmann::json& mine, const char* name_key) {
  nlohmann::json deviations = nlohmann::json::object();
  for (const auto& [key, value] : paper.items())
    if (key != name_key && mine[key] != value) deviations[key] = {{"paper", value}, {"here", mine[key]}};
  return deviations;
}

}  // namespace navbench::learn
