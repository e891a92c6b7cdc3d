# Google Benchmark programs (docs/performance.md says how to run them and
# what they measured). They need the host library, so they build with it.
if(NOT BIS_BUILD_HOST)
  return()
endif()
find_package(benchmark REQUIRED)

# bis_add_benchmark(<name> <sources>...): build/bin/<name>, next to `bis`,
# so the bundled plugins are found the same way.
function(bis_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bis_host benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
                             BIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} bis_all_plugins)
  if(BIS_BUILD_TESTS)
    # Proves the program runs; no timing is asserted.
    add_test(NAME ${name}_smoke
             COMMAND ${name} --benchmark_min_time=0.001
                     --benchmark_format=console)
    set_tests_properties(${name}_smoke PROPERTIES LABELS bench TIMEOUT 60)
  endif()
endfunction()

bis_add_benchmark(bis_bench_frame frame_bench.cc)
bis_add_benchmark(bis_bench_closest_points closest_points_bench.cc)
bis_add_benchmark(bis_bench_kalman kalman_bench.cc)
bis_add_benchmark(bis_bench_qp qp_bench.cc)
