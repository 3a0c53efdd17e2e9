# libFuzzer harnesses for the readers; only with -DVOCALIP_FUZZ=ON and clang (see scripts/fuzz.sh).
# Configure the library with -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link" so the code under
# test is instrumented too.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VOCALIP_FUZZ needs clang (CC=clang CXX=clang++)")
endif()

set(VOCALIP_FUZZERS labels model lip_track manifest english japanese audio gltf video face_tracking)
foreach(name IN LISTS VOCALIP_FUZZERS)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE vocalip_lib)
  target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined -Wall -Wextra)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The video readers are capture's (ffmpeg, dlib).
target_link_libraries(video_fuzzer PRIVATE vocalip_capture)
target_link_libraries(face_tracking_fuzzer PRIVATE vocalip_capture)
add_custom_target(fuzzers)
foreach(name IN LISTS VOCALIP_FUZZERS)
  add_dependencies(fuzzers ${name}_fuzzer)
endforeach()

# The face tracking fuzzer reads one GRID video at start (never copied into the project).
get_filename_component(VOCALIP_FUZZ_SHARED_DATA ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
target_compile_definitions(face_tracking_fuzzer PRIVATE VOCALIP_SHARED_DATA_DEFAULT="${VOCALIP_FUZZ_SHARED_DATA}")
