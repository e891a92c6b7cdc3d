# Fails when a file of the project cites a file the repository does not
# hold: the notes on the original benchmark that the code once cited (the
# project's own account is docs/original-semantics.md), a sibling folder
# beside the checkout, or the paper's text file. The project cites only
# itself.
#   cmake -DSOURCE_DIR=<dir> -P CheckCitations.cmake
# In a git checkout the files are git's tracked files; elsewhere (a source
# tarball, the test's own fixture) every file under SOURCE_DIR but build*/,
# node_modules/ and .git/. tests/fixtures/ is not searched (the check's own
# fixture plants such citations). Binary files are searched by their
# printable strings.
cmake_minimum_required(VERSION 3.25)
if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "CheckCitations.cmake: SOURCE_DIR is not set")
endif()

# Written with character classes so that this file does not match itself.
set(patterns "REFERENCE[.]md" "[.][.]/shared" "000_ce5b17c041a699a[3]")
list(JOIN patterns "|" regex)

find_package(Git QUIET)
set(files)
if(GIT_FOUND AND EXISTS ${SOURCE_DIR}/.git)
  # core.quotepath off: names as they are, one a line.
  execute_process(
    COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} -c core.quotepath=off ls-files
    OUTPUT_VARIABLE listed RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "git ls-files failed in ${SOURCE_DIR}")
  endif()
  string(STRIP "${listed}" listed)
  string(REPLACE "\n" ";" files "${listed}")
else()
  file(GLOB_RECURSE files RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/*)
  list(FILTER files EXCLUDE REGEX "(^|/)(build[^/]*|node_modules|[.]git)/")
endif()
list(FILTER files EXCLUDE REGEX "^tests/fixtures/")

set(hits)
foreach(f ${files})
  # A tracked symlink (or a file deleted in the work tree) has no text here.
  if(IS_DIRECTORY ${SOURCE_DIR}/${f} OR NOT EXISTS ${SOURCE_DIR}/${f})
    continue()
  endif()
  file(STRINGS ${SOURCE_DIR}/${f} lines REGEX "${regex}")
  foreach(line IN LISTS lines)
    string(STRIP "${line}" line)
    list(APPEND hits "${f}: ${line}")
  endforeach()
endforeach()
list(LENGTH files n)
list(LENGTH hits h)
if(h GREATER 0)
  foreach(hit IN LISTS hits)
    message(NOTICE "${hit}")
  endforeach()
  message(FATAL_ERROR "${h} citations of files outside the repository "
    "(cite the project's own docs, e.g. docs/original-semantics.md)")
endif()
message(STATUS "${n} files cite nothing outside the repository")
