# libFuzzer targets: scenario and experiment parsing plus validation
# (bis_fuzz_inputs), URDF text (bis_fuzz_urdf, below).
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
  ${src}/sim/disturbances.cc
  ${src}/sim/episode.cc
  ${src}/sim/episode_request.cc
  ${src}/sim/kalman_filter.cc
  ${src}/sim/world_entity.cc)
# The host's precompiled header (defined in platform/src).
bis_use_pch(bis_fuzz_host host)
target_include_directories(bis_fuzz_host PUBLIC ${src})
target_link_libraries(bis_fuzz_host PUBLIC bis::sdk bis_proto
                      Boost::filesystem fcl ${CMAKE_DL_LIBS} Threads::Threads)

add_executable(bis_fuzz_inputs fuzz_inputs.cc)
target_link_libraries(bis_fuzz_inputs PRIVATE bis_fuzz_host)
target_link_options(bis_fuzz_inputs PRIVATE -fsanitize=fuzzer)

# libFuzzer target over URDF text (the URDF robots' reading: the structure
# checks, urdfdom, kdl_parser). Its two sources only, not the plugin's
# model library, to keep the fuzz build short; the Debian libraries are
# found by plugins/robots/urdf/CMakeLists.txt.
set(urdf ${PROJECT_SOURCE_DIR}/plugins/robots/urdf)
add_executable(bis_fuzz_urdf fuzz_urdf.cc ${urdf}/urdf_chain.cc
               ${urdf}/urdf_structure.cc)
target_include_directories(bis_fuzz_urdf PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
target_include_directories(bis_fuzz_urdf SYSTEM PRIVATE ${BIS_URDFDOM_INCLUDE}
                           ${BIS_KDL_PARSER_INCLUDE} ${BIS_TINYXML2_INCLUDE})
target_link_libraries(bis_fuzz_urdf PRIVATE bis::sdk ${BIS_KDL_PARSER} ${BIS_KDL}
                      ${BIS_URDFDOM_MODEL} ${BIS_CONSOLE_BRIDGE} ${BIS_TINYXML2})
target_link_options(bis_fuzz_urdf PRIVATE -fsanitize=fuzzer)
