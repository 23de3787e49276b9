# navbench_sim: scene model, collision (Bullet), rendering (EGL/GL), simulator.
add_library(navbench_sim
  Pose.cpp
  Scene.cpp
  Observation.cpp
  ImageIO.cpp
  EglContext.cpp
  Renderer.cpp
  CollisionWorld.cpp
  MotionNoise.cpp
  Simulator.cpp
)
navbench_include_root(navbench_sim sim)
target_include_directories(navbench_sim PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(navbench_sim
  PUBLIC navbench_core Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE navbench_warnings ${BULLET_LIBRARIES} OpenGL::OpenGL OpenGL::EGL Threads::Threads)
