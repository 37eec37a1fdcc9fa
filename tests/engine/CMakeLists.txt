file(GLOB ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
scole_add_test_suite(engine_tests SOURCES ${ENGINE_TEST_SOURCES} LIBS scole_engine)

# A dedicated executable: it replaces malloc to count the right-hand side's allocations.
scole_add_test_suite(engine_alloc_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/alloc/rhs_allocation_test.cpp LIBS scole_engine)
