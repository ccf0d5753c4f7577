# Fails when a doctest TEST_CASE name holds a ';'. CTest's discovery reads the names as a CMake
# list, so "A; B" became two tests, "A" and " B", each matching no test case: both ran nothing
# and passed (16 such phantoms were found in session 8). Use ',' instead.
file(GLOB_RECURSE sources "${SOURCE_DIR}/tests/*.cpp")
set(offending "")
foreach(source IN LISTS sources)
  file(STRINGS "${source}" lines REGEX "TEST_CASE\\(\"[^\"]*;")
  foreach(line IN LISTS lines)
    string(APPEND offending "\n  ${source}: ${line}")
  endforeach()
endforeach()
if(offending)
  message(FATAL_ERROR "test names with ';' (ctest splits them into tests that run nothing):${offending}")
endif()
