# Google Benchmark programs (not run by the test suite; see bench/README.md).
add_executable(scole_bench engine_bench.cpp maneuver_bench.cpp)
target_link_libraries(scole_bench PRIVATE scole_engine benchmark::benchmark)
