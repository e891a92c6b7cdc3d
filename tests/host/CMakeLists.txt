# Host tests.

# Analysis, diff and export: the diff and export tests also run the binary.
# Each carries the label host_<name> (ctest -L host_diff).
bis_add_gtest(host_analysis_test SOURCES analysis_test.cc LIBS bis_host
              LABELS host_analysis)
foreach(t diff export)
  bis_add_gtest(host_${t}_test SOURCES ${t}_test.cc
                $<$<STREQUAL:${t},diff>:diff_cli_test.cc> LIBS bis_host
                LABELS host_${t})
  target_compile_definitions(host_${t}_test PRIVATE
                             BIS_BINARY="$<TARGET_FILE:bis>")
  add_dependencies(host_${t}_test bis)
endforeach()
