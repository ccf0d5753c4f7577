include(/usr/lib/cmake/doctest/doctest.cmake OPTIONAL RESULT_VARIABLE SM_DOCTEST_CMAKE)

add_library(sm_test_support STATIC support/scenes.cpp support/random_edits.cpp)
target_include_directories(sm_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sm_test_support PUBLIC sm_ops)
sm_target_warnings(sm_test_support)

# One doctest executable per source folder; every TEST_CASE becomes its own ctest test.
function(sm_test_suite name)
  add_executable(${name} support/doctest_main.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE sm_test_support doctest::doctest)
  sm_target_warnings(${name})
  doctest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                         PROPERTIES ENVIRONMENT "SM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

sm_test_suite(sm_model_tests
  model/test_mesh.cpp
  model/test_segmentation.cpp
  model/test_document.cpp
  model/test_mask.cpp
  model/test_ids.cpp
)
sm_test_suite(sm_ops_tests
  ops/test_validation.cpp
  ops/test_inverse.cpp
  ops/test_change.cpp
  ops/test_history.cpp
  ops/test_history_property.cpp
)

sm_test_suite(sm_format_tests
  format/test_atomic_file.cpp
  # -- native document file and journal --
  # -- mesh interchange (PLY, OBJ) --
  # -- text op log (JSON lines) --
)
target_link_libraries(sm_format_tests PRIVATE sm_format)

# Architecture: each folder includes only what DESIGN.md's dependency graph allows.
add_test(NAME architecture.folders_include_only_what_the_dependency_graph_allows
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)

if(SM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
