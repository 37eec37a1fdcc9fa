# GoogleTest suites, one executable per source folder, registered with CTest.
include(GoogleTest)

# scole_add_test_suite(NAME SOURCES... LIBS ...)
function(scole_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(STATUS "${name}: no test sources yet, skipped")
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SCOLE_SOURCE_DIR="${SCOLE_SOURCE_DIR}"
                                             SCOLE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${ARG_PROPERTIES})
endfunction()

foreach(suite engine api db server fuzz browser outside)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
