# cmake -DFILE=<file> -DLIMIT=<n> -P check_line_count.cmake: the file (the
# guide's controller, extracted at configure time) has 1..LIMIT lines,
# blank ones included.
file(READ ${FILE} content)
string(REGEX MATCHALL "\n" newlines "${content}")
list(LENGTH newlines n)
if(n EQUAL 0 OR n GREATER ${LIMIT})
  message(FATAL_ERROR "${FILE}: ${n} lines, expected 1 to ${LIMIT}")
endif()
message(STATUS "${FILE}: ${n} lines")
