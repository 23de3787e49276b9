# navbench_learn: everything that touches libtorch (tensors from cv::Mat,
# ResNet-18, thread setup, the training loop with checkpoints, the click
# network). Only this target and learned-agent targets see torch; headers
# without torch (ClickTraining.h) keep the CLI's translation units light.
add_library(navbench_learn
  TensorImage.cpp
  ResNet.cpp
  TorchThreads.cpp
  Trainer.cpp
  ClickTraining.cpp
)
navbench_include_root(navbench_learn learn)
target_link_libraries(navbench_learn
  PUBLIC navbench_core navbench_demos ${OpenCV_LIBS} ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
