find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/*_test.cpp is one test program. Tests that need ../shared/data find it through
# VOCALIP_SHARED_DATA (default: the shared/ folder beside the repository) and skip with a message if absent.
get_filename_component(VOCALIP_DEFAULT_SHARED_DATA ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
file(GLOB VOCALIP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source IN LISTS VOCALIP_TESTS)
  get_filename_component(name ${test_source} NAME_WE)
  add_executable(${name} ${test_source} test_support.cpp)
  target_link_libraries(${name} PRIVATE vocalip_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    VOCALIP_SHARED_DATA_DEFAULT="${VOCALIP_DEFAULT_SHARED_DATA}"
    VOCALIP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    VOCALIP_CLI_PATH="$<TARGET_FILE:vocalip>"
    VOCALIP_BUILD_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The tests of capture/ and render/ link their libraries (which bring ffmpeg and dlib, cairo).
target_link_libraries(capture_test PRIVATE vocalip_capture)
target_link_libraries(render_test PRIVATE vocalip_render)

# vocalip view's test talks HTTP to the running command (cpp-httplib, found beside the vocalip target).
target_link_libraries(view_test PRIVATE PkgConfig::HTTPLIB)

# Browser tests: node scripts driving Debian's Chromium through playwright-core. Exit code 77 (no Chromium or
# no web/node_modules) is reported as skipped.
find_program(NODE node)
if(NODE)
  add_test(NAME viewer_e2e COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer_e2e.mjs $<TARGET_FILE:vocalip> ${CMAKE_BINARY_DIR})
  set_tests_properties(viewer_e2e PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# Independent readers of the glTF exports (tests/browser/*.mjs, node with web/node_modules): three.js and
# three-vrm in headless Chromium through playwright-core, and the Khronos glTF Validator; each skips (exit 77)
# where Chromium or web/node_modules is missing.
find_program(NODE_PROGRAM node)
if(NODE_PROGRAM)
  set(VOCALIP_BROWSER_TEST_INPUTS $<TARGET_FILE:vocalip> ${CMAKE_BINARY_DIR}/examples/vocalip-head.vrm
      ${CMAKE_BINARY_DIR}/examples/hello.wav ${CMAKE_SOURCE_DIR}/examples/hello.txt)
  foreach(browser_test vrma gltf_apply gltf_validate)
    add_test(NAME browser_${browser_test}
             COMMAND ${NODE_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/browser/${browser_test}_test.mjs ${VOCALIP_BROWSER_TEST_INPUTS})
    set_tests_properties(browser_${browser_test} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
