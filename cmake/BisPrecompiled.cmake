# Precompiled headers: the heavy headers that most translation units of a
# kind include (the standard library, Eigen, Boost.Random, protobuf and the
# generated messages, gtest), parsed once per kind instead of once per file.
# Parsing them was about 60% of a typical host test's compile time, paid
# twice per test run (the normal and the sanitizer build).
#
# bis_precompile(<target> <header>) gives <target> the precompiled <header>.
# Targets that name the same header and are built the same way (position-
# independent code for libraries, position-independent executables for
# programs: GCC refuses a PCH built the other way) share one PCH through
# REUSE_FROM: the first such target builds it, the others reuse it. Nothing
# depends on it for correctness: every file still includes what it uses, a
# PCH that does not fit is skipped by the compiler (and -Winvalid-pch says
# so), and BIS_PRECOMPILE_HEADERS=OFF builds without.
option(BIS_PRECOMPILE_HEADERS "Precompile the common heavy headers" ON)

function(bis_precompile target header)
  if(NOT BIS_PRECOMPILE_HEADERS)
    return()
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    set(kind exe)
  else()
    set(kind pic)
  endif()
  string(MAKE_C_IDENTIFIER "bis_pch_${header}_${kind}" key)
  get_property(owner GLOBAL PROPERTY ${key})
  if(owner)
    target_precompile_headers(${target} REUSE_FROM ${owner})
  else()
    target_precompile_headers(${target} PRIVATE ${header})
    set_property(GLOBAL PROPERTY ${key} ${target})
  endif()
  target_compile_options(${target} PRIVATE -Winvalid-pch)
endfunction()
