# One Google Benchmark program per bench_*.cpp file. See docs/benchmarks.md.
file(GLOB TEBENCH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${TEBENCH_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tebench_harness benchmark::benchmark)
endforeach()
