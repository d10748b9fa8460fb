find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per module test file: tests/<module>_test.cpp.
file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(file ${unit_tests})
  get_filename_component(name ${file} NAME_WE)
  # <module>_test links that module only, so each module's tests build alone;
  # other tests link the whole application.
  string(REGEX REPLACE "_test$" "" module ${name})
  if(TARGET wingbeat_${module})
    set(lib wingbeat_${module})
  else()
    set(lib wingbeat_app)
  endif()
  add_executable(${name} ${file})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    WINGBEAT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    WINGBEAT_BINARY="${CMAKE_BINARY_DIR}/wingbeat")
  if(lib STREQUAL wingbeat_app)
    add_dependencies(${name} wingbeat)  # these tests also run the command
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    PROPERTIES ENVIRONMENT "WINGBEAT_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp")
endforeach()

# Tests that drive the real command: tests/cli/*.sh, each gets the binary and
# the source dir.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(file ${cli_tests})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME cli.${name}
    COMMAND bash ${file} $<TARGET_FILE:wingbeat> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/${name})
endforeach()
# The glTF checks that drive outside programs (docs/gltf.md): run once, under
# the Release build, never skipped.
set_tests_properties(cli.gltf_validator cli.gltf_blender cli.gltf_web cli.gltf_blender_bird
  cli.gltf_skinned cli.gltf_blender_skinned cli.gltf_blender_tail cli.compositing_blender
  cli.camera_track_blender
  PROPERTIES
  LABELS real_tool TIMEOUT 1500)
# tools/bench-vs-cycles.sh and tools/quality-vs-cycles.sh against Blender's Cycles (issues 15, 16).
set_tests_properties(cli.vs_cycles PROPERTIES LABELS real_tool TIMEOUT 1500)
add_subdirectory(references)

# `wingbeat farm` on a real one-node Slurm (tools/slurm/cluster.sh): real_tool,
# alone (it needs the machine's two CPUs for its two-at-a-time tasks).
add_test(NAME farm.slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/slurm.sh $<TARGET_FILE:wingbeat> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/test-tmp/farm_slurm)
set_tests_properties(farm.slurm PROPERTIES LABELS real_tool RUN_SERIAL TRUE TIMEOUT 900)
# A wrong cross-module include fails the build (see wingbeat_module).
add_test(NAME boundaries.wrong_include_fails
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/boundaries/check.sh ${CMAKE_CXX_COMPILER}
                 ${CMAKE_BINARY_DIR}/modules)
