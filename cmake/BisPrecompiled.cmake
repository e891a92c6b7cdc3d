# Precompiled headers: the heavy headers that most translation units of a
# kind include (the standard library, Eigen, Boost.Random, protobuf and the
# generated messages, gtest), parsed once per kind instead of once per file.
# Parsing them was about 60% of a typical host test's compile time, paid
# twice per test run (the normal and the sanitizer build).
#
#   bis_define_pch(<name> HEADER <file> LIBS <targets>...)
#   bis_use_pch(<target> <name>)
#
# GCC uses a PCH only where it was built the same way: the same -fPIC or
# -fPIE, and every macro it was built with defined the same. So each kind
# is built once per code model by an object library of its own, whose only
# definitions are those of LIBS (which every user of the kind links too),
# and the users take it with REUSE_FROM. Nothing depends on it for
# correctness: every file still includes what it uses, a PCH that does not
# fit is skipped by the compiler (-Winvalid-pch says so), and
# -DBIS_PRECOMPILE_HEADERS=OFF builds without.
option(BIS_PRECOMPILE_HEADERS "Precompile the common heavy headers" ON)

function(bis_define_pch name)
  cmake_parse_arguments(ARG "" "HEADER" "LIBS" ${ARGN})
  set_property(GLOBAL PROPERTY bis_pch_${name}_header ${ARG_HEADER})
  set_property(GLOBAL PROPERTY bis_pch_${name}_libs ${ARG_LIBS})
endfunction()

function(bis_use_pch target name)
  if(NOT BIS_PRECOMPILE_HEADERS)
    return()
  endif()
  get_property(header GLOBAL PROPERTY bis_pch_${name}_header)
  get_property(libs GLOBAL PROPERTY bis_pch_${name}_libs)
  if(NOT header)
    message(FATAL_ERROR "bis_use_pch: no precompiled header '${name}'")
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    set(model pie)
  else()
    set(model pic)
  endif()
  set(owner bis_pch_${name}_${model})
  if(NOT TARGET ${owner})
    # An empty source, written into the build tree: CMake builds the PCH
    # as part of compiling it.
    set(anchor ${CMAKE_BINARY_DIR}/pch/${owner}.cc)
    if(NOT EXISTS ${anchor})
      file(WRITE ${anchor} "// Builds ${owner}'s precompiled header.\n")
    endif()
    add_library(${owner} OBJECT ${anchor})
    target_link_libraries(${owner} PRIVATE ${libs})
    target_precompile_headers(${owner} PRIVATE ${header})
    target_compile_options(${owner} PRIVATE -Winvalid-pch)
    if(model STREQUAL "pie")
      # Built as the programs are: CMake gives executables -fPIE, object
      # libraries -fPIC.
      set_target_properties(${owner} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
      target_compile_options(${owner} PRIVATE -fPIE)
    endif()
  endif()
  target_precompile_headers(${target} REUSE_FROM ${owner})
  target_compile_options(${target} PRIVATE -Winvalid-pch)
endfunction()
