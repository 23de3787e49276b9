#include "learn/Trainer.h"

#include "core/AtomicFile.h"

#include "core/Error.h"
#include "core/Progress.h"
#include "core/SeededRng.h"
#include "learn/TorchIo.h"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

namespace navbench::learn {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string epochDir(int epoch) { return fmt::format("epoch_{:04d}", epoch); }

/// The progress line: redrawn in place on a terminal, a log line every 10 s
/// (and at each epoch's end) otherwise.
class TrainProgress {
 public:
  TrainProgress(std::string label, int epochs, size_t iterations)
      : label_(std::move(label)), epochs_(epochs), iterations_(iterations), tty_(::isatty(::fileno(stderr)) != 0) {}

  void update(int epoch, size_t it, double loss, size_t done_here, size_t left, bool end_of_epoch) {
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (!tty_ && !end_of_epoch && std::chrono::duration<double>(now - last_).count() < 10.0) return;
    last_ = now;
    const double rate = elapsed > 0 ? static_cast<double>(done_here) / elapsed : 0.0;
    const std::string line =
        fmt::format("{}: epoch {}/{} it {}/{} loss {:.5f} {:.1f} it/s ETA {}", label_, epoch, epochs_, it, iterations_,
                    loss, rate, rate > 0 ? shortDuration(static_cast<double>(left) / rate) : std::string("?"));
    if (tty_)
      std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), end_of_epoch ? "\n" : "");
    else
      std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  }

 private:
  std::string label_;
  int epochs_;
  size_t iterations_;
  bool tty_;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

nlohmann::json historyJson(const std::vector<EpochRecord>& h) {
  nlohmann::json out = nlohmann::json::array();
  for (const EpochRecord& r : h) {
    nlohmann::json e = {{"epoch", r.epoch}, {"loss", r.loss}, {"seconds", r.seconds}};
    if (std::isfinite(r.val_loss)) e["val_loss"] = r.val_loss;
    out.push_back(e);
  }
  return out;
}

}  // namespace

std::string latestCheckpoint(const std::string& model_dir) {
  const fs::path dir = fs::path(model_dir) / "checkpoints";
  std::string best;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return best;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("epoch_", 0) != 0 || name.find('.') != std::string::npos) continue;  // skips *.tmp
    if (!fs::exists(e.path() / "state.json") || !fs::exists(e.path() / "checkpoint.pt")) continue;
    if (best.empty() || name > fs::path(best).filename().string()) best = e.path().string();
  }
  return best;
}

Trainer::Trainer(TrainerConfig config, torch::nn::Module& model, torch::optim::Optimizer& optimizer)
    : config_(std::move(config)), model_(model), optimizer_(optimizer), shuffle_(mixSeed(config_.seed)) {
  if (config_.out.empty()) fail("trainer: no model directory given");
  if (config_.epochs < 1) fail("trainer: epochs must be at least 1, got {}", config_.epochs);
  if (config_.batch_size < 1) fail("trainer: batch size must be at least 1, got {}", config_.batch_size);
}

int Trainer::restore() {
  restored_ = true;
  const std::string last = latestCheckpoint(config_.out);
  std::error_code ec;
  const bool has_run = !last.empty() || fs::exists(fs::path(config_.out) / "model.json", ec);
  if (!config_.resume) {
    if (has_run)
      fail("'{}' already holds a trained or training model: pass --resume to continue it, or pick another "
           "directory",
           config_.out);
    return 0;
  }
  if (last.empty()) return 0;  // nothing to resume: start fresh
  const fs::path state_path = fs::path(last) / "state.json";
  nlohmann::json state;
  int done = 0;
  try {
    std::ifstream in(state_path);
    in >> state;
    done = state.value("epoch", 0);
    for (const auto& [key, value] : config_.settings.items()) {
      if (!state.at("settings").contains(key) || state["settings"][key] != value)
        fail("cannot resume '{}': its '{}' is {}, this run asks for {}", config_.out, key,
             state["settings"].value(key, nlohmann::json()).dump(), value.dump());
    }
    history_.clear();
    for (const auto& r : state.at("history"))
      history_.push_back({r.at("epoch").get<int>(), r.at("loss").get<double>(), r.at("seconds").get<double>(),
                          r.value("val_loss", std::numeric_limits<double>::quiet_NaN())});
    wall_seconds_ = state.at("wall_seconds").get<double>();
    std::istringstream rng(state.at("shuffle_rng").get<std::string>());
    rng >> shuffle_;
    if (!rng) fail("'{}': field shuffle_rng is not a generator state", state_path.string());
  } catch (const nlohmann::json::exception& e) {
    fail("'{}': malformed checkpoint state: {}", state_path.string(), e.what());
  }
  learn::loadTrainingArchive(fs::path(last) / "checkpoint.pt", model_, optimizer_);
  resumed_from_ = done;
  std::fprintf(stderr, "%s: resumed from %s (epoch %d of %d done)\n", config_.label.c_str(), last.c_str(), done,
               config_.epochs);
  return done;
}

void Trainer::checkpoint(int epoch) {
  const fs::path root = fs::path(config_.out) / "checkpoints";
  const fs::path final_dir = root / epochDir(epoch), tmp = root / (epochDir(epoch) + ".tmp");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) fail("cannot create '{}': {}", tmp.string(), ec.message());
  learn::saveTrainingArchive(tmp / "checkpoint.pt", model_, optimizer_);
  std::ostringstream rng;
  rng << shuffle_;
  nlohmann::json state;
  state["epoch"] = epoch;
  state["epochs"] = config_.epochs;
  state["settings"] = config_.settings;
  state["history"] = historyJson(history_);
  state["wall_seconds"] = wall_seconds_;
  state["shuffle_rng"] = rng.str();
  writeFileAtomic((tmp / "state.json").string(), state.dump(2) + "\n");
  fs::remove_all(final_dir, ec);
  fs::rename(tmp, final_dir, ec);
  if (ec) fail("cannot rename '{}' to '{}': {}", tmp.string(), final_dir.string(), ec.message());
  // The newest two are kept: the last one and one to fall back on.
  for (int old = epoch - 2; old >= 1; --old) {
    const fs::path p = root / epochDir(old);
    if (!fs::exists(p)) break;
    fs::remove_all(p, ec);
  }
}

std::vector<std::vector<size_t>> Trainer::epochBatches(size_t samples) {
  if (config_.plan) return config_.plan(shuffle_);
  return splitBatches(sampleOrder(samples, &shuffle_), static_cast<size_t>(config_.batch_size));
}

const std::vector<EpochRecord>& Trainer::fit(const BatchSource& data, const Step& step,
                                             const Validate& validate,
                                             const std::function<void(const EpochRecord&)>& after_epoch) {
  if (!restored_) restore();
  if (data.size() == 0) fail("trainer: the dataset has no samples");
  const int first = static_cast<int>(history_.size());
  if (first >= config_.epochs) return history_;
  std::error_code ec;
  fs::create_directories(config_.out, ec);
  if (ec) fail("cannot create '{}': {}", config_.out, ec.message());
  // One stream for every epoch left, so renderers are made once; the
  // shuffle state at each epoch's end goes into its checkpoint.
  std::vector<std::vector<size_t>> all;
  std::vector<std::mt19937_64> states;
  std::vector<size_t> per_epoch;  // batches of each epoch left
  const std::mt19937_64 before = shuffle_;
  for (int e = first; e < config_.epochs; ++e) {
    auto batches = epochBatches(data.size());
    if (batches.empty()) fail("trainer: epoch {} has no batches", e + 1);
    per_epoch.push_back(batches.size());
    all.insert(all.end(), std::make_move_iterator(batches.begin()), std::make_move_iterator(batches.end()));
    states.push_back(shuffle_);
  }
  shuffle_ = before;
  const size_t total_here = all.size();
  std::unique_ptr<BatchStream> loader;
  if (config_.render) loader = data.stream(std::move(all), config_.width, config_.height, config_.render_workers);
  TrainProgress progress(config_.label, config_.epochs, per_epoch.front());
  ImageBatch batch;
  size_t done_here = 0;
  model_.train();
  for (int e = first; e < config_.epochs; ++e) {
    const auto t0 = Clock::now();
    double sum = 0.0;
    const size_t iterations = per_epoch[static_cast<size_t>(e - first)];
    for (size_t it = 0; it < iterations; ++it) {
      if (!loader)
        batch.samples = all[done_here];
      else if (!loader->next(batch))
        fail("trainer: the frame loader ended early");
      const double loss = step(batch);
      if (!std::isfinite(loss)) fail("trainer: the loss is {} at epoch {} iteration {}", loss, e + 1, it + 1);
      sum += loss;
      ++done_here;
      progress.update(e + 1, it + 1, sum / static_cast<double>(it + 1), done_here, total_here - done_here,
                      it + 1 == iterations);
    }
    EpochRecord r;
    r.epoch = e + 1;
    r.loss = sum / static_cast<double>(iterations);
    if (validate) {
      r.val_loss = validate();
      model_.train();
      std::fprintf(stderr, "%s: epoch %d held-out loss %.5f\n", config_.label.c_str(), r.epoch, r.val_loss);
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    wall_seconds_ += r.seconds;
    history_.push_back(r);
    shuffle_ = states[static_cast<size_t>(e - first)];
    checkpoint(r.epoch);
    if (after_epoch) after_epoch(r);
  }
  return history_;
}

std::function<std::vector<std::vector<size_t>>(std::mt19937_64&)> shuffledPlan(std::vector<size_t> units,
                                                                                 size_t batch) {
  return [units = std::move(units), batch](std::mt19937_64& rng) {
    std::vector<size_t> order = sampleOrder(units.size(), &rng);
    for (size_t& i : order) i = units[i];
    return splitBatches(order, batch);
  };
}

}  // namespace navbench::learn
