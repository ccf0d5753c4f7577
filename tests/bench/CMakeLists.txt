# Benchmarks: programs that print figures against the issues' targets (not run by ctest).
add_executable(history_bench history_bench.cpp)
target_link_libraries(history_bench PRIVATE sm_test_support)
sm_target_warnings(history_bench)

add_executable(mesh_import_bench mesh_import_bench.cpp)
target_link_libraries(mesh_import_bench PRIVATE sm_format sm_test_support OpenMeshCore)
sm_target_warnings(mesh_import_bench)
add_executable(format_bench format_bench.cpp)
target_link_libraries(format_bench PRIVATE sm_test_support sm_format)
sm_target_warnings(format_bench)
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE sm_algorithms)
sm_target_warnings(render_bench)
