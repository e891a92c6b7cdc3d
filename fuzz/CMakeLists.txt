# libFuzzer target over scenario and experiment parsing plus validation.
# Configured only with -DBIS_FUZZ=ON and clang (see README, "Fuzzing and
# sanitizers"); what it links is built with coverage instrumentation, ASan
# and UBSan. It compiles only the host code its inputs reach (loading,
# parsing, validation, planning and what those link), not all of bis_host.
set(src ${PROJECT_SOURCE_DIR}/platform/src)
add_library(bis_fuzz_host STATIC
  ${src}/experiment/experiment_plan.cc
  ${src}/geometry/closest_points.cc
  ${src}/io/input_manifest.cc
  ${src}/io/proto_io.cc
  ${src}/io/safe_file.cc
  ${src}/loader/content_hash.cc
  ${src}/loader/instances.cc
  ${src}/loader/nearest_name.cc
  ${src}/loader/params.cc
  ${src}/loader/plugin_registry.cc
  ${src}/metrics/episode_metrics.cc
  ${src}/run/journal.cc
  ${src}/run/run_plan.cc
  ${src}/run/worker_pool.cc
  ${src}/scenario/scenario_set.cc
  ${src}/sim/agent.cc
  ${src}/sim/control_call.cc
  ${src}/sim/episode.cc
  ${src}/sim/episode_request.cc
  ${src}/sim/kalman_filter.cc
  ${src}/sim/world_entity.cc)
target_include_directories(bis_fuzz_host PUBLIC ${src})
target_link_libraries(bis_fuzz_host PUBLIC bis::sdk bis_proto
                      Boost::filesystem fcl ${CMAKE_DL_LIBS} Threads::Threads)

add_executable(bis_fuzz_inputs fuzz_inputs.cc)
target_link_libraries(bis_fuzz_inputs PRIVATE bis_fuzz_host)
target_link_options(bis_fuzz_inputs PRIVATE -fsanitize=fuzzer)
