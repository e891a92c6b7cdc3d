# The `bis` command, one file per subcommand.
add_executable(bis
  main.cc commands.cc common_flags.cc flags.cc summary.cc
  cmd_diff.cc cmd_export.cc
  cmd_generate.cc cmd_plugins.cc cmd_run.cc cmd_sweep.cc cmd_leaderboard.cc cmd_frontier.cc)
target_sources(bis PRIVATE cmd_report.cc cmd_replay.cc cmd_merge.cc
  cmd_import_original.cc cmd_falsify.cc cmd_certify.cc cmd_kernel.cc single_configuration.cc
  leaderboard_files.cc robustness_track.cc)
target_link_libraries(bis PRIVATE bis_host bis_falsify bis_certify gflags)
target_include_directories(bis PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
bis_use_pch(bis host)
target_compile_definitions(bis PRIVATE BIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS bis RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bis/scenarios OPTIONAL)
