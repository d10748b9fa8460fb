# Reference tests (docs/regression.md): each scene in scenes/ and each still
# in stills.txt is rendered small and compared with its image in this folder;
# then tests that those comparisons can fail, and that renders are
# deterministic. `ctest -R reference` runs the reference ones;
# tools/update-references.sh regenerates the images.

set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.sh)
set(scratch ${CMAKE_BINARY_DIR}/test-tmp/references)
set(common $<TARGET_FILE:wingbeat> ${CMAKE_SOURCE_DIR} ${scratch})

# A new scene gets its test at the next build (CONFIGURE_DEPENDS), and fails
# until its reference is committed.
file(GLOB scenes CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenes/*.toml)
foreach(scene ${scenes})
  get_filename_component(name ${scene} NAME_WE)
  add_test(NAME reference.scene.${name} COMMAND bash ${check} ${common} scene ${name})
endforeach()
# The 100 000-bird murmuration plans for minutes even in a Release build: it
# runs there, not under the sanitizers (tools/test.sh leaves out `large`).
if(TEST reference.scene.murmuration)
  set_tests_properties(reference.scene.murmuration PROPERTIES LABELS large)
endif()

set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/stills.txt)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/stills.txt still_lines REGEX "^[A-Za-z0-9_]")
foreach(line ${still_lines})
  string(REGEX MATCH "^[A-Za-z0-9_-]+" name "${line}")
  add_test(NAME reference.still.${name} COMMAND bash ${check} ${common} still ${name})
endforeach()

add_test(NAME reference.complete COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/complete.sh ${common})
foreach(case spp seed pixel shift size channels unreadable)
  add_test(NAME reference.can_fail.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can_fail.sh ${common} ${case})
endforeach()
foreach(case twice threads)
  add_test(NAME determinism.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/determinism.sh ${common} ${case})
endforeach()
