# Checks against tools nobody on the team wrote (CTest label "outside"). Each test skips with a
# message when its tool is missing (scripts/test-packages.txt installs them).
add_executable(outside_tests calculix_test.cpp)
target_link_libraries(outside_tests PRIVATE scole_api GTest::gtest_main)
target_compile_definitions(outside_tests PRIVATE SCOLE_SOURCE_DIR="${SCOLE_SOURCE_DIR}" SCOLE_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(outside_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS outside)
