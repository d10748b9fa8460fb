# Throwaway mesh preview, built on its own (not by the main CMake):
#   cmake -S tools/mesh_preview -B build-preview -G Ninja && ninja -C build-preview
#   build-preview/mesh_preview out/mesh_preview
cmake_minimum_required(VERSION 3.25)
project(mesh_preview LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_BUILD_TYPE Release)
find_package(glm REQUIRED)
# Debian's OpenImageIO CMake target names /usr/include/opencv4, which may be
# absent; link the libraries directly.
set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
file(GLOB geometry ${root}/src/geometry/*.cpp)
add_executable(mesh_preview mesh_preview.cpp ${geometry} ${root}/src/motion/rig.cpp
  ${root}/src/motion/species.cpp ${root}/src/motion/wingbeat.cpp)
target_include_directories(mesh_preview PRIVATE ${root}/src)
target_link_libraries(mesh_preview PRIVATE glm::glm OpenImageIO OpenImageIO_Util)
