# navbench_learn: everything that touches libtorch (tensors from cv::Mat,
# ResNet-18, thread setup; later demonstration datasets, the training loop,
# checkpoints). Only this target and learned-agent targets see torch.
add_library(navbench_learn
  TensorImage.cpp
  ResNet.cpp
  TorchThreads.cpp
)
navbench_include_root(navbench_learn learn)
target_link_libraries(navbench_learn
  PUBLIC navbench_core ${OpenCV_LIBS} ${TORCH_LIBRARIES}
  PRIVATE navbench_warnings)
