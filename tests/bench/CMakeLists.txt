# Benchmarks: programs that print figures against the issues' targets (not run by ctest).
add_executable(history_bench history_bench.cpp)
target_link_libraries(history_bench PRIVATE sm_test_support)
sm_target_warnings(history_bench)
