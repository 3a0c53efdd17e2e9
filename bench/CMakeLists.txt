find_package(benchmark REQUIRED)
# Every bench/*_bench.cpp is one Google Benchmark program (not part of the test suite).
file(GLOB VOCALIP_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(bench_source IN LISTS VOCALIP_BENCHES)
  get_filename_component(name ${bench_source} NAME_WE)
  add_executable(${name} ${bench_source})
  target_link_libraries(${name} PRIVATE vocalip_lib benchmark::benchmark)
endforeach()
target_link_libraries(capture_bench PRIVATE vocalip_capture)

# Alignment accuracy against reference labels and real-time factor: a plain program that prints tables
# (run it through bench/run_alignment_accuracy.sh).
add_executable(alignment_accuracy alignment_accuracy.cpp)
target_link_libraries(alignment_accuracy PRIVATE vocalip_lib)
get_filename_component(VOCALIP_BENCH_SHARED_DATA ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
target_compile_definitions(alignment_accuracy PRIVATE
  VOCALIP_SHARED_DATA_DEFAULT="${VOCALIP_BENCH_SHARED_DATA}"
  VOCALIP_BENCH_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Synthesis accuracy on the GRID validation split against measured lips: one table (bench/run_synthesis_accuracy.sh).
add_executable(synthesis_accuracy synthesis_accuracy.cpp synthesis_choices.cpp grid_sets.cpp synthesis_methods.cpp voice_only_methods.cpp lip_scores.cpp)
target_link_libraries(synthesis_accuracy PRIVATE vocalip_capture)
target_compile_definitions(synthesis_accuracy PRIVATE VOCALIP_SHARED_DATA_DEFAULT="${VOCALIP_BENCH_SHARED_DATA}")

# Streaming lip sync against the offline result of the same audio and text: one table (bench/stream_accuracy.cpp).
add_executable(stream_accuracy stream_accuracy.cpp)
target_link_libraries(stream_accuracy PRIVATE vocalip_lib)
target_compile_definitions(stream_accuracy PRIVATE VOCALIP_SHARED_DATA_DEFAULT="${VOCALIP_BENCH_SHARED_DATA}")

# Soak of vocalip stream: an hour of speech through the program, memory, piece latency and frames (issue 15).
add_executable(stream_soak stream_soak.cpp)
target_link_libraries(stream_soak PRIVATE vocalip_lib)
target_compile_definitions(stream_soak PRIVATE VOCALIP_SHARED_DATA_DEFAULT="${VOCALIP_BENCH_SHARED_DATA}")

# Japanese lip sync from the voice alone against the same with the transcript, on ja-speech: one table.
add_executable(japanese_voice_only japanese_voice_only.cpp)
target_link_libraries(japanese_voice_only PRIVATE vocalip_lib)
target_compile_definitions(japanese_voice_only PRIVATE VOCALIP_SHARED_DATA_DEFAULT="${VOCALIP_BENCH_SHARED_DATA}")

# Voice-only recognition confidence on development speech, music and noise: one table (bench/run_recognition_confidence.sh).
add_executable(recognition_confidence recognition_confidence.cpp)
target_link_libraries(recognition_confidence PRIVATE vocalip_lib)
