# Controller and SDK tests: the QP solvers, the energy functions, Theorem 1
# on random data and on every robot model, and the controller plugins through
# their ABI tables. Suite names start with "controllers_" so that
# `ctest -R controllers` selects them.
bis_add_gtest(controllers_qp_test SOURCES qp_test.cc qp_weighted_test.cc
              LABELS controllers)
bis_add_gtest(controllers_energy_test SOURCES energy_test.cc
              LABELS controllers)
bis_add_gtest(controllers_theorem1_test SOURCES theorem1_test.cc
              LABELS controllers)
bis_add_gtest(controllers_methods_test
              SOURCES hand_example_test.cc equivalence_test.cc
                      multi_pair_test.cc
              LABELS controllers)
# These two redefine eigen_assert before Eigen is included
# (eigen_no_malloc.hpp), so they cannot start from a header that has Eigen.
set_source_files_properties(no_allocation_test.cc unified_beta_test.cc
                            PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
bis_add_gtest(controllers_no_allocation_test SOURCES no_allocation_test.cc
              LABELS controllers)
bis_add_gtest(controllers_wrapper_test SOURCES wrapper_boundary_test.cc
              LABELS controllers)
# bfm's reproduction of BIS v1.0's barrier QP (bis_double_reference).
bis_add_gtest(controllers_bis_quirks_test SOURCES bis_double_reference_test.cc
              LABELS controllers)
bis_add_gtest(controllers_unified_beta_test SOURCES unified_beta_test.cc LABELS controllers)
# Weighted metrics and the nullspace controller.
bis_add_gtest(controllers_weighted_test SOURCES weighted_methods_test.cc
              LABELS controllers)
# Length-dimensioned defaults follow the scenario's length_scale.
bis_add_gtest(controllers_length_scale_test SOURCES length_scale_test.cc
              LABELS controllers)
