# navbench_sim: scene model, collision (Bullet), rendering (EGL/GL), simulator.
add_library(navbench_sim
  Pose.cpp
  Scene.cpp
  Observation.cpp
  ImageIO.cpp
  EglContext.cpp
  Renderer.cpp
  CollisionWorld.cpp
  Simulator.cpp
)
target_include_directories(navbench_sim PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(navbench_sim
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS} fmt::fmt
  PRIVATE navbench_warnings ${BULLET_LIBRARIES} OpenGL::OpenGL OpenGL::EGL Threads::Threads)
