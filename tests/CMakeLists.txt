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
# The VMC test receives what vocalip sends with liblo's server (vocalip itself opens liblo with dlopen).
target_link_libraries(vmc_test PRIVATE PkgConfig::LIBLO)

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

# The senone scorer's test compares with PocketSphinx's own scoring, so it uses PocketSphinx directly.
target_include_directories(senone_scorer_test PRIVATE ${POCKETSPHINX_INCLUDE_DIRS})
target_compile_definitions(senone_scorer_test PRIVATE VOCALIP_POCKETSPHINX_MODEL_DIR_FOR_TESTS="${VOCALIP_POCKETSPHINX_MODEL_DIR}/en-us")

# The Blender add-on in real headless Blender (tests/blender/addon_test.py), a ctest test per test method so they
# run in parallel; each skips (exit 77) where Blender is not installed.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/blender/addon_test.py VOCALIP_BLENDER_TESTS REGEX "^    def test_")
foreach(line IN LISTS VOCALIP_BLENDER_TESTS)
  string(REGEX REPLACE "^    def (test_[a-z0-9_]+).*" "\\1" method "${line}")
  add_test(NAME BlenderAddon.${method}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_addon_test.sh ${CMAKE_BINARY_DIR}/integrations/vocalip_blender.zip
                   $<TARGET_FILE:vocalip> ${CMAKE_BINARY_DIR}/examples/hello.wav ${CMAKE_SOURCE_DIR}/examples/hello.txt
                   AddonTest.${method})
  set_tests_properties(BlenderAddon.${method} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
add_test(NAME BlenderAddon.the_panel_and_the_modal_run_work_in_the_interface
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_addon_test.sh --window ${CMAKE_BINARY_DIR}/integrations/vocalip_blender.zip
                 $<TARGET_FILE:vocalip> ${CMAKE_BINARY_DIR}/examples/hello.wav ${CMAKE_SOURCE_DIR}/examples/hello.txt)
set_tests_properties(BlenderAddon.the_panel_and_the_modal_run_work_in_the_interface PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/blender/addon_test.py)

# The C library as other languages meet it: through its header and libvocalip.so.
target_link_libraries(c_api_test PRIVATE vocalip_shared)
# The installed library, header and pkg-config file, as a C program is built against them.
set(VOCALIP_INSTALL_TEST_CFLAGS "")
if(VOCALIP_SANITIZE)
  set(VOCALIP_INSTALL_TEST_CFLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME InstalledLibrary
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} "${VOCALIP_INSTALL_TEST_CFLAGS}")
set_tests_properties(InstalledLibrary PROPERTIES TIMEOUT 300)
# The Python binding (integrations/python/vocalip.py, ctypes) on the built library; not in the sanitizer build, whose
# library Python cannot load without the sanitizer's runtime first.
find_program(VOCALIP_PYTHON3 python3)
if(VOCALIP_PYTHON3 AND NOT VOCALIP_SANITIZE)
  add_test(NAME PythonBinding COMMAND ${VOCALIP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/vocalip_python_test.py
                                      ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(PythonBinding PROPERTIES TIMEOUT 300)
endif()
