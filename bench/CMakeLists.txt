find_package(benchmark REQUIRED)
# Every bench/*_bench.cpp is one Google Benchmark program (not part of the test suite).
file(GLOB VOCALIP_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(bench_source IN LISTS VOCALIP_BENCHES)
  get_filename_component(name ${bench_source} NAME_WE)
  add_executable(${name} ${bench_source})
  target_link_libraries(${name} PRIVATE vocalip_lib benchmark::benchmark)
endforeach()
