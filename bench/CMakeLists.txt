# Google Benchmark programs (not run by the test suite; see bench/README.md).
add_executable(scole_bench engine_bench.cpp maneuver_bench.cpp)
target_link_libraries(scole_bench PRIVATE scole_engine scole_api benchmark::benchmark)

# Request-body parsing (api::parse_json).
add_executable(scole_parse_bench parse_bench.cpp)
target_link_libraries(scole_parse_bench PRIVATE scole_api benchmark::benchmark)

# The job process runner's per-job cost (server/job_process.hpp), thread vs process.
add_executable(scole_job_runner_bench job_runner_bench.cpp)
target_link_libraries(scole_job_runner_bench PRIVATE scole_server benchmark::benchmark)
target_compile_definitions(scole_job_runner_bench PRIVATE SCOLE_EXE="$<TARGET_FILE:scole>")
add_dependencies(scole_job_runner_bench scole)
