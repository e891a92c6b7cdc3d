# Host tests.

# Each carries the label host_<name> (ctest -L host_analysis).
bis_add_gtest(host_analysis_test SOURCES analysis_test.cc LIBS bis_host
              LABELS host_analysis)
