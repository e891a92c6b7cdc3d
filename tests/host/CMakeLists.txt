# Host tests: unit tests of the host library and end-to-end tests that run
# the `bis` binary as a user does.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/fixtures/plugins
                 ${CMAKE_BINARY_DIR}/tests/fixtures/build)

# bis_add_host_test(<name> SOURCES ...): linked with the host library, told
# where the binary, the sources, the fixtures and a scratch folder are.
function(bis_add_host_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS" ${ARGN})
  bis_add_gtest(${name} SOURCES ${ARG_SOURCES} LIBS bis_host
                LABELS ${ARG_LABELS})
  target_compile_definitions(${name} PRIVATE
    BIS_BINARY="$<TARGET_FILE:bis>"
    BIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BIS_BUILD_DIR="${CMAKE_BINARY_DIR}"
    BIS_FIXTURE_DIR="${CMAKE_BINARY_DIR}/tests/fixtures"
    BIS_TEST_SCRATCH="${CMAKE_BINARY_DIR}/tests/scratch")
  add_dependencies(${name} bis bis_all_plugins ${BIS_FIXTURE_TARGETS})
endfunction()

bis_add_host_test(host_loader_test SOURCES loader_test.cc)
# ABI 1.2: older and later 1.x libraries, configured libraries.
bis_add_host_test(host_abi_compat_test SOURCES abi_compat_test.cc)
bis_add_host_test(host_params_test SOURCES params_test.cc)
bis_add_host_test(host_metrics_test SOURCES metrics_test.cc)
bis_add_host_test(host_estimation_test SOURCES kalman_filter_test.cc)
bis_add_host_test(host_geometry_test SOURCES closest_points_test.cc)
bis_add_host_test(host_cli_test SOURCES cli_test.cc)
# Scenario validation (crowds, obstacles) and when human plugins load.
bis_add_host_test(host_scenario_set_test SOURCES scenario_set_test.cc)
# The scenario generator: the bundled sets byte for byte, crowds.
bis_add_host_test(host_generator_test SOURCES generator_test.cc)
# Scaled worlds (bis generate --scale) and the bundled arms set.
bis_add_host_test(host_scale_test SOURCES scale_test.cc)
# URDF robots from the command line (--urdf, unusable files).
bis_add_host_test(host_urdf_cli_test SOURCES urdf_cli_test.cc)
# Defaults that work: a user's arm in the scaled world on defaults alone.
bis_add_host_test(host_urdf_defaults_test SOURCES urdf_defaults_test.cc)
# Worlds with several humans and obstacles, Theorem 1 per constraint.
bis_add_host_test(host_crowd_episode_test SOURCES crowd_episode_test.cc)
bis_add_host_test(host_nullspace_episode_test SOURCES nullspace_episode_test.cc)
# The attacker and adversarial humans: the envelope over whole episodes, the
# bang-bang closed form, the policy's selection and fingerprint.
bis_add_host_test(host_attacker_test SOURCES attacker_episode_test.cc)
bis_add_host_test(host_bundled_experiments_test
                  SOURCES bundled_experiments_test.cc)

# Analysis, diff and export: the diff and export tests also run the binary.
# Each carries the label host_<name> (ctest -L host_diff).
bis_add_gtest(host_analysis_test SOURCES analysis_test.cc LIBS bis_host
              LABELS host_analysis)
bis_add_gtest(host_uncertainty_test SOURCES uncertainty_test.cc LIBS bis_host
              LABELS host_analysis)
# Methods against their baselines at equal safety (hand-made samples).
bis_add_gtest(host_equal_safety_test SOURCES equal_safety_test.cc
              LIBS bis_host LABELS host_analysis)
bis_add_host_test(host_reference_comparison_test
                  SOURCES reference_comparison_test.cc LABELS host_analysis)
foreach(t diff export)
  bis_add_gtest(host_${t}_test SOURCES ${t}_test.cc
                $<$<STREQUAL:${t},diff>:diff_cli_test.cc> LIBS bis_host
                LABELS host_${t})
  target_compile_definitions(host_${t}_test PRIVATE
    BIS_BINARY="$<TARGET_FILE:bis>"
    BIS_TEST_SCRATCH="${CMAKE_BINARY_DIR}/tests/scratch")
  add_dependencies(host_${t}_test bis)
endforeach()
# The result format: a committed format-1 file read by diff, export, report.
bis_add_host_test(host_result_format_test SOURCES result_format_test.cc)
bis_add_host_test(host_sweep_test SOURCES sweep_test.cc)
# Sweeps across processes: shards and merge; mpirun in a BIS_WITH_MPI build
# (ctest -L distributed).
bis_add_host_test(host_distributed_test SOURCES distributed_test.cc
                  falsify_mpi_test.cc LABELS distributed)
if(BIS_WITH_MPI)
  target_compile_definitions(host_distributed_test PRIVATE
                             BIS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# Reliability: faulty plugins in one sweep, kill -9 and resume, malformed
# inputs, plugin trust (ctest -L reliability).
foreach(t fault journal malformed_input trust)
  bis_add_host_test(host_${t}_test SOURCES ${t}_test.cc LABELS reliability)
endforeach()
# Integrity, in one program (one link, not five): a result's identity
# (swapped libraries, scenarios found by content, contenders), outputs and
# reads (links, truncation, bounds), scenario files and bis generate (exact
# sensing, every field range-checked, sets whole or not at all), processes
# and the command line (workers die with their host, Python imports and
# exits bounded, flags and numbers checked), URDF files that were read wrong
# or crashed every command.
bis_add_host_test(host_integrity_test
                  SOURCES identity_test.cc file_safety_test.cc
                          scenario_integrity_test.cc process_test.cc
                          urdf_reliability_test.cc
                  LABELS reliability)
if(TARGET bis_python_bridge)
  add_dependencies(host_integrity_test bis_python_bridge)
endif()
# The report and replay pages in headless Chromium (screenshots land in
# tests/screenshots of the build folder).
bis_add_host_test(host_report_test SOURCES report_test.cc)
# The browser tests check Chromium drawing pages that bis wrote; Chromium is
# not instrumented, so a sanitizer build does not build them (writing those
# pages stays covered there by the report and replay tests in-process).
if(NOT BIS_SANITIZE)
  # The pages' layout at 1200 x 800 in headless Chromium: width, markers,
  # labels, the profile's lines, the replay's title, legend, grid and lengths.
  bis_add_host_test(host_report_layout_test SOURCES report_layout_test.cc
                    LABELS browser)
  # The replay's 3-D view (three.js on WebGL, SwiftShader) in headless
  # Chromium; its screenshot is decoded with zlib (ctest -L browser).
  find_package(ZLIB REQUIRED)
  bis_add_host_test(host_replay_3d_test SOURCES replay_3d_test.cc
                    LABELS browser)
  target_link_libraries(host_replay_3d_test PRIVATE ZLIB::ZLIB)
endif()
bis_add_host_test(host_episode_test SOURCES episode_test.cc)
# bis leaderboard: tracks, statistics, contenders (the example controller).
bis_add_host_test(host_leaderboard_test SOURCES leaderboard_test.cc
                  robustness_track_test.cc)
# bis leaderboard with baselines: the equal-safety section in every output.
bis_add_host_test(host_equal_safety_leaderboard_test
                  SOURCES equal_safety_leaderboard_test.cc)
# The original benchmark's scenarios: bis import-original and scenarios/original.
bis_add_host_test(host_original_import_test SOURCES original_import_test.cc)
# Fidelity: the Table I experiment against the original benchmark's result
# for every configuration (ctest -L fidelity; about a minute on two cores,
# ten times that at -O1 under the sanitizers, whose build leaves it out: the
# sweep's code paths are all run there by the smoke, fault and shard tests).
if(NOT BIS_SANITIZE)
  bis_add_host_test(host_fidelity_test SOURCES fidelity_test.cc
                    LABELS fidelity)
endif()
# What controllers are told about the human under estimation and
# frame_timing (GROUND_TRUTH, BIS_LOOKAHEAD).
bis_add_host_test(host_bis_semantics_test SOURCES bis_semantics_test.cc)

# bis falsify: the search space, the batched CMA-ES, a closed-form answer,
# and the command (counterexamples that reproduce, determinism, better than
# random sampling).
bis_add_host_test(host_falsify_test SOURCES falsify_search_test.cc
                  falsify_cli_test.cc falsify_attacker_test.cc
                  LABELS falsify)
target_link_libraries(host_falsify_test PRIVATE bis_falsify Pagmo::pagmo)

bis_add_host_test(host_disturbance_test
                  SOURCES disturbance_test.cc disturbance_plan_test.cc
                  degradation_test.cc)

# bis certify: the closed form on ball2d, counterexamples recomputed and
# run, not-falsified configurations against humans inside the bound.
bis_add_host_test(host_certify_test SOURCES certify_test.cc LABELS certify)
# The discriminating kernel's solver: the line's closed form, refinement.
bis_add_host_test(host_viability_kernel_test SOURCES viability_kernel_test.cc
                  LABELS certify)
target_link_libraries(host_viability_kernel_test PRIVATE bis_certify)
