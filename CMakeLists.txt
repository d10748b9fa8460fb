cmake_minimum_required(VERSION 3.25)
project(wingbeat VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(WINGBEAT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(WINGBEAT_FUZZ "Build the libFuzzer scene target (needs clang)" OFF)

find_package(glm REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(GIF REQUIRED)  # giflib: per-frame delays of the GIF preview
# OpenColorIO 2.1: the display and view transforms of PNG/JPEG/GIF (docs/colour.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenColorIO REQUIRED IMPORTED_TARGET OpenColorIO>=2.1)
# Debian's OpenImageIO config lists /usr/include/opencv4 even without OpenCV
# installed; keep only include folders that exist.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
find_package(TBB REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(hwy REQUIRED)  # Highway: the batched poses' SIMD lanes (src/motion/pose_batch.cpp)

# Warnings are errors, for every target of the project.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
# GCC 12 reports -Wrestrict inside libstdc++'s own std::string at -O3, a known
# false positive (GCC bug 105329); nothing in our code can fix it.
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
add_compile_definitions(WINGBEAT_VERSION="${PROJECT_VERSION}")
if(WINGBEAT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WINGBEAT_FUZZ)
  # Every library the fuzz target reaches is instrumented, not only its own
  # file: libFuzzer needs coverage inside the parser, and the sanitizers must
  # see the parser's memory.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The scene module's TOML parser. In the fuzz build toml++ is compiled from its
# headers: Debian's libtomlplusplus.so is neither instrumented nor sanitised,
# so the fuzzer would be blind inside the parser it fuzzes.
add_library(wingbeat_toml INTERFACE)
if(WINGBEAT_FUZZ)
  target_compile_definitions(wingbeat_toml INTERFACE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(wingbeat_toml INTERFACE tomlplusplus::tomlplusplus)
endif()

# One library per module; files are picked up by folder so that a new file
# needs no edit here. wingbeat_module(NAME [MODULES m...] [LIBS lib...]):
# MODULES are the project modules NAME links, LIBS the outside libraries.
#
# Module boundaries: a module compiles against its own include folder,
# build/modules/NAME, which holds one symlink per module it may see, itself
# and the modules it links (transitively, as their headers include theirs),
# each pointing at src/<module>. `#include "render/world.h"` from a module that
# does not link render finds no such file and the build fails
# (tests/boundaries checks this).
function(wingbeat_module name)
  cmake_parse_arguments(M "" "" "MODULES;LIBS" ${ARGN})
  set(visible ${name})
  foreach(dep ${M_MODULES})
    get_property(dep_visible GLOBAL PROPERTY wingbeat_${dep}_visible)
    if(NOT dep_visible)
      message(FATAL_ERROR "module ${name} links ${dep}, which is not defined yet")
    endif()
    list(APPEND visible ${dep_visible})
  endforeach()
  list(REMOVE_DUPLICATES visible)
  set_property(GLOBAL PROPERTY wingbeat_${name}_visible ${visible})
  set(inc ${CMAKE_BINARY_DIR}/modules/${name})
  file(REMOVE_RECURSE ${inc})
  file(MAKE_DIRECTORY ${inc})
  foreach(m ${visible})
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/src/${m} ${inc}/${m} SYMBOLIC)
  endforeach()
  list(TRANSFORM M_MODULES PREPEND wingbeat_ OUTPUT_VARIABLE module_targets)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(wingbeat_${name} STATIC ${srcs})
    target_include_directories(wingbeat_${name} PUBLIC ${inc})
    target_link_libraries(wingbeat_${name} PUBLIC ${module_targets} ${M_LIBS})
  else()  # a module with headers only (or not written yet)
    add_library(wingbeat_${name} INTERFACE)
    target_include_directories(wingbeat_${name} INTERFACE ${inc})
    target_link_libraries(wingbeat_${name} INTERFACE ${module_targets} ${M_LIBS})
  endif()
endfunction()

wingbeat_module(util)
wingbeat_module(motion MODULES util LIBS glm::glm hwy::hwy)
# The batched poses repeat pose()'s operations in its order: no a·b + c
# fused into one FMA (one rounding instead of two) on the FMA targets.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/motion/pose_batch.cpp PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)
wingbeat_module(geometry MODULES motion)
wingbeat_module(flock MODULES motion LIBS TBB::tbb)
wingbeat_module(scene MODULES motion flock LIBS wingbeat_toml)
wingbeat_module(frames MODULES util LIBS glm::glm OpenImageIO::OpenImageIO GIF::GIF
                PkgConfig::OpenColorIO)
# The project's own OCIO config (share/ocio), found from the source tree
# unless installed next to the binary (frames/display_transform.h).
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/frames/display_transform.cpp PROPERTIES
  COMPILE_DEFINITIONS "WINGBEAT_OCIO_DIR=\"${CMAKE_SOURCE_DIR}/share/ocio\"")
wingbeat_module(figure MODULES frames)
wingbeat_module(regress MODULES figure frames)
# glTF in and out: no Embree, no OpenImageIO (docs/gltf.md).
wingbeat_module(gltf MODULES geometry scene LIBS TinyGLTF::TinyGLTF)
# three.js for `export --html`, from the npm package tools/install-deps.sh
# installs (tools/node/package-lock.json pins it), built into the binary.
set(WINGBEAT_THREE_DIR ${CMAKE_SOURCE_DIR}/tools/node/node_modules/three)
set(_three_files build/three.core.js build/three.module.js examples/jsm/loaders/GLTFLoader.js
    examples/jsm/utils/BufferGeometryUtils.js examples/jsm/utils/SkeletonUtils.js package.json)
list(TRANSFORM _three_files PREPEND ${WINGBEAT_THREE_DIR}/)
foreach(f ${_three_files})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} is missing: run tools/install-deps.sh (it runs npm ci in tools/node)")
  endif()
endforeach()
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/gltf/three_sources.cpp PROPERTIES
  COMPILE_DEFINITIONS "WINGBEAT_THREE_DIR=\"${WINGBEAT_THREE_DIR}\""
  OBJECT_DEPENDS "${_three_files}")
# Cryptomatte's MurmurHash3_x86_32 (Debian's libmurmurhash-dev).
find_library(MURMURHASH_LIBRARY murmurhash REQUIRED)
wingbeat_module(render MODULES geometry scene frames LIBS embree TBB::tbb Threads::Threads mvec
                ${MURMURHASH_LIBRARY})
wingbeat_module(app MODULES render scene regress figure frames gltf LIBS CLI11::CLI11)

add_executable(wingbeat src/main.cpp)
target_link_libraries(wingbeat PRIVATE wingbeat_app)

# The scenes' glTF props are made by scripts in the repository, not committed
# as binaries: scenes/props/tower.glb (scenes/pigeon_tower.toml) from
# tools/props/make_tower.py, on every build where the script changed.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(WINGBEAT_TOWER ${CMAKE_SOURCE_DIR}/scenes/props/tower.glb)
add_custom_command(OUTPUT ${WINGBEAT_TOWER}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_SOURCE_DIR}/scenes/props
  COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tools/props/make_tower.py ${WINGBEAT_TOWER}
  DEPENDS ${CMAKE_SOURCE_DIR}/tools/props/make_tower.py
  COMMENT "Making scenes/props/tower.glb (tools/props/make_tower.py)")
# scenes/props/post.glb (scenes/takeoff_landing.toml): the same script's --post.
set(WINGBEAT_POST ${CMAKE_SOURCE_DIR}/scenes/props/post.glb)
add_custom_command(OUTPUT ${WINGBEAT_POST}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_SOURCE_DIR}/scenes/props
  COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/tools/props/make_tower.py ${WINGBEAT_POST} --post
  DEPENDS ${CMAKE_SOURCE_DIR}/tools/props/make_tower.py
  COMMENT "Making scenes/props/post.glb (tools/props/make_tower.py --post)")
add_custom_target(scene_props ALL DEPENDS ${WINGBEAT_TOWER} ${WINGBEAT_POST})

if(WINGBEAT_FUZZ)
  add_executable(fuzz_scene tests/fuzz/fuzz_scene.cpp)
  target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_scene PRIVATE wingbeat_scene)
  add_executable(fuzz_gltf tests/fuzz/fuzz_gltf.cpp)
  target_link_options(fuzz_gltf PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_gltf PRIVATE wingbeat_gltf)
endif()

# A driver for profiling the batched poses (tools/motion_probe): built only
# when asked for (`cmake --build build --target pose_probe`), not a test.
add_executable(pose_probe EXCLUDE_FROM_ALL tools/motion_probe/pose_probe.cpp)
target_link_libraries(pose_probe PRIVATE wingbeat_scene)

enable_testing()
add_subdirectory(tests)
