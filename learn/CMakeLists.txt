# navbench_learn: generic libtorch, shared by the learned agents (tensors from
# cv::Mat, ResNet-18, thread setup, the training loop with checkpoints over a
# BatchSource, module and float-array files, contrastive learning (SMoG,
# MoCo) and the frozen latent encoder FeudalNav trains and BC reuses). It
# depends on core only: data comes in through core/ImageBatch.h. Only this
# target and learned-agent targets see torch; its torch-free headers
# (LatentEncoder.h) reach the CLI through navbench_learn_headers.
add_library(navbench_learn
  TensorImage.cpp
  ResNet.cpp
  TorchThreads.cpp
  Trainer.cpp
  TorchIo.cpp
  Contrastive.cpp
  LatentEncoder.cpp
)
navbench_include_root(navbench_learn learn)
target_link_libraries(navbench_learn
  PUBLIC navbench_core ${OpenCV_LIBS} ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
