# cmake -DCXX=... -DSDK=<platform/include> -DEIGEN=<eigen include>
#       -DSOURCE=<probe.cc> -DPROBES=<n> -P check_compile_fail.cmake
# Probe 0 must compile; probes 1..PROBES must fail to compile, each with an
# error (not, say, a missing header, which would make every probe fail).
foreach(probe RANGE 0 ${PROBES})
  execute_process(
    COMMAND ${CXX} -std=c++20 -fsyntax-only -I${SDK} -isystem ${EIGEN}
            -DPROBE=${probe} ${SOURCE}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(probe EQUAL 0)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "probe 0 (the SDK's own way) does not compile:\n${err}")
    endif()
  else()
    if(rc EQUAL 0)
      message(FATAL_ERROR "probe ${probe} compiled: the raw ABI struct is reachable through the SDK's public types")
    endif()
    if(NOT err MATCHES "error:.*(raw|out_|private|reset)")
      message(FATAL_ERROR "probe ${probe} failed for another reason:\n${err}")
    endif()
  endif()
endforeach()
message(STATUS "probe 0 compiles; probes 1..${PROBES} are refused")
