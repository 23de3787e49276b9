# navbench_scenes: procedural homes, textures, mesh import/export (assimp).
add_library(navbench_scenes
  MeshLoader.cpp
  MeshBuilder.cpp
  Textures.cpp
  HomeGenerator.cpp
  FloorPlan.cpp
  HomeMaterials.cpp
  RoomSides.cpp
  RoomMeshes.cpp
  RoomShell.cpp
  RoomGrid.cpp
  FurniturePieces.cpp
  FurniturePlacement.cpp
  WallDecorations.cpp
  BakedLight.cpp
  MeshExporter.cpp
  SceneSet.cpp
  TopDown.cpp
)
navbench_include_root(navbench_scenes scenes)
target_link_libraries(navbench_scenes
  PUBLIC navbench_sim
  PRIVATE navbench_warnings assimp::assimp nlohmann_json::nlohmann_json)
