# The host library: everything the `bis` command does, so tests and
# benchmarks link the same code.
find_package(Git QUIET)
set(BIS_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE BIS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
    ERROR_QUIET RESULT_VARIABLE git_rc)
  if(NOT git_rc EQUAL 0)
    set(BIS_GIT_COMMIT "unknown")
  endif()
endif()
configure_file(results/build_info.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/results/build_info.h @ONLY)

add_library(bis_host STATIC
  analysis/frontier.cc
  analysis/paper_table.cc
  analysis/hybrid_score.cc
  analysis/method_analysis.cc
  analysis/method_points.cc
  analysis/reference_comparison.cc
  analysis/score_table.cc
  analysis/track_analysis.cc
  analysis/track_report.cc
  analysis/uncertainty.cc
  analysis/uncertainty_samples.cc
  analysis/worst_case.cc
  analysis/degradation.cc
  analysis/equal_safety.cc
  analysis/equal_safety_report.cc
  analysis/resampling.cc
  diff/result_diff.cc
  experiment/experiment_plan.cc
  export/result_table.cc
  export/table_format.cc
  geometry/closest_points.cc
  io/input_manifest.cc
  io/json.cc
  io/proto_io.cc
  io/safe_file.cc
  loader/content_hash.cc
  loader/instances.cc
  loader/nearest_name.cc
  loader/params.cc
  loader/plugin_registry.cc
  metrics/episode_metrics.cc
  results/fingerprint.cc
  results/provenance.cc
  results/result_merge.cc
  results/result_format.cc
  run/execute.cc
  run/journal.cc
  run/run_plan.cc
  run/shard.cc
  run/worker_pool.cc
  scenario/generator.cc
  scenario/original_import.cc
  scenario/scale.cc
  scenario/scenario_set.cc
  sim/agent.cc
  sim/control_call.cc
  sim/disturbances.cc
  sim/episode.cc
  sim/episode_request.cc
  sim/kalman_filter.cc
  sim/world_entity.cc
  report/plot.cc
  report/replay_page.cc
  report/report_data.cc
  report/method_colors.cc
  report/report_page.cc
  report/robustness_page.cc
  report/config_labels.cc
  report/phase_figures.cc
  report/score_tables.cc
  report/tradeoff_figures.cc
  report/trajectory_figures.cc
  report/equal_safety_html.cc
  report/svg.cc)
if(BIS_SANITIZE)
  # content_hash.cc is Boost's SHA-1 over whole plugin files, run at every
  # bis start; instrumented, it was 89% of the time of `bis plugins` and
  # made the sanitizer pass's process-spawning tests 20-40x slower than
  # the normal pass. Its input is file bytes read into a vector the
  # instrumented caller owns, so leaving this one file uninstrumented
  # loses next to no coverage.
  set_source_files_properties(loader/content_hash.cc PROPERTIES
    COMPILE_OPTIONS "-fno-sanitize=address,undefined;-O2"
    SKIP_PRECOMPILE_HEADERS ON)
endif()
target_include_directories(bis_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
# The host's precompiled header, for the host, the command and (with gtest)
# the host tests.
bis_define_pch(host HEADER ${CMAKE_CURRENT_SOURCE_DIR}/precompiled.h
               LIBS bis::sdk bis_proto Boost::filesystem)
bis_use_pch(bis_host host)
target_link_libraries(bis_host PUBLIC bis::sdk bis_proto Boost::filesystem
                      fcl nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
                      Threads::Threads)
# three.js, embedded for the replay's 3-D view (report/web_assets.h).
include(${PROJECT_SOURCE_DIR}/cmake/EmbedWeb.cmake)
bis_add_web_assets(bis_web_assets)
target_link_libraries(bis_host PUBLIC bis_web_assets)
# The MPI sweep, or the stand-ins that refuse to run under mpirun.
if(BIS_WITH_MPI)
  target_sources(bis_host PRIVATE run/mpi_sweep.cc)
  # The C API only: the deprecated C++ bindings are not needed.
  target_compile_definitions(bis_host PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(bis_host PUBLIC MPI::MPI_C)
else()
  target_sources(bis_host PRIVATE run/mpi_unavailable.cc)
endif()

# bis falsify's search: apart from bis_host so that only the command and its
# tests link pagmo (and its TBB).
add_library(bis_falsify STATIC
  falsify/attacker_space.cc
  falsify/cmaes_batches.cc
  falsify/falsification_join.cc
  falsify/falsification_run.cc
  falsify/human_motion.cc
  falsify/search.cc)
target_link_libraries(bis_falsify PUBLIC bis_host PRIVATE Pagmo::pagmo)
bis_use_pch(bis_falsify host)

# bis certify's feasibility search (docs/certificates.md): beside
# bis_falsify, whose counterexample helpers it shares, and like it the only
# users of pagmo are the command and its tests.
add_library(bis_certify STATIC
  certify/certify.cc
  certify/feasibility.cc
  certify/viability_kernel.cc)
target_link_libraries(bis_certify PUBLIC bis_falsify PRIVATE Pagmo::pagmo)
bis_use_pch(bis_certify host)
