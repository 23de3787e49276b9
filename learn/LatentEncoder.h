#pragma once
// A frozen image encoder shared by learned agents: FeudalNav's high-level
// manager trains it contrastively (SMoG; MoCo as the paper's baseline) and
// the behaviour-cloning baselines reuse it. It lives in learn/ because two
// agents share it. Torch-free header; the definitions need libtorch.
//
// An encoder directory NAME/ (e.g. an HLM model's smog/) holds
//   encoder.pt     the weights (the contrastive network's state dict)
//   model.json     its manifest (LatentEncoderManifest): how to build the network
#include "core/ImageBatch.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cv {
class Mat;
}

namespace navbench::learn {

/// What an encoder directory's model.json records: the network's shape.
/// The only code that knows that file's keys.
struct LatentEncoderManifest {
  int width = 128, height = 96;  ///< input frame size (RGB)
  int resnet_width = 64;         ///< ResNet-18's first-stage channels
  int hidden = 2048;             ///< projector (and predictor) hidden width
  int dimension = 128;           ///< the feature
  bool predictor = true;         ///< SMoG's network has one, MoCo's not
  uint64_t seed = 0;             ///< the training seed (random_init draws from it)
};

/// Writes DIR/model.json atomically.
void writeLatentEncoderManifest(const std::string& dir, const LatentEncoderManifest& manifest);
/// Reads DIR/model.json; navbench::Error naming the file and field for a
/// missing file, malformed JSON or a value out of range.
LatentEncoderManifest readLatentEncoderManifest(const std::string& dir);

/// Frames (ImageBatch, RGB used) to L2-normalised features.
class LatentEncoder {
 public:
  virtual ~LatentEncoder() = default;
  virtual int dimension() const = 0;
  virtual int width() const = 0;  ///< the input size frames must be rendered at
  virtual int height() const = 0;
  /// count x dimension floats, row-major, replacing `out`.
  virtual void encode(const ImageBatch& batch, std::vector<float>& out) = 0;
};

/// Encodes every sample of `source` with `encoder` in batches of `batch`,
/// rendered on `workers` threads: source.size() x dimension floats in sample
/// order. Shows progress as `stage`.
std::vector<float> encodeAll(const BatchSource& source, LatentEncoder& encoder, size_t batch, int workers,
                             const char* stage);

/// encodeAll, kept in the float file `cache`: read from it when it exists,
/// else computed and written there (trainers cache their frozen features).
std::vector<float> encodeAllCached(const BatchSource& source, LatentEncoder& encoder, const std::string& cache,
                                   int workers, const char* stage);

/// Features of RGB frames (CV_8UC3, any size, area-resized to the encoder's
/// input as trainers render it), count x dimension floats. Throws
/// navbench::Error naming `who` for a frame of another type.
std::vector<float> encodeFrames(LatentEncoder& encoder, const std::vector<const cv::Mat*>& rgb, const char* who);

/// The encoders a model directory can give: "smog", "moco" (trained with
/// --baselines) and "random_init" (a ResNet-18 of smog's shape with seeded
/// random weights: ImageNet weights cannot be had offline).
inline const std::vector<std::string>& latentEncoderNames() {
  static const std::vector<std::string> names = {"smog", "moco", "random_init"};
  return names;
}

/// The encoder `name` of `model_dir` (its subdirectory of that name; random_init
/// takes smog's manifest), torch using `threads` threads (0: one per core).
/// Throws navbench::Error naming the file when the manifest or weights are
/// missing, and for an unknown name.
std::unique_ptr<LatentEncoder> loadLatentEncoder(const std::string& model_dir, const std::string& name, int threads);

}  // namespace navbench::learn
