# Each subfolder is one plugin library.
add_subdirectory(heuristic_human)
add_subdirectory(attacker)
