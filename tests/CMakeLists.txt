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
