# Each subfolder but common/ is one plugin library; common/ holds the
# header-only engines they share.
add_subdirectory(none)
add_subdirectory(pfm)
add_subdirectory(sma)
add_subdirectory(ssa)
add_subdirectory(bfm)
add_subdirectory(sss)
add_subdirectory(unified)
add_subdirectory(nullspace)
