# The store tests: SQLite in a temp folder; PostgreSQL in a throwaway cluster that the CTest
# fixture db_pg starts (tests/pg_cluster.sh: initdb in /tmp, a unix socket, as "nobody" when run
# as root), each test in a database of its own. Without PostgreSQL those tests skip, saying so.
set(DB_PG_URL_FILE ${CMAKE_CURRENT_BINARY_DIR}/pg-cluster-url)
file(GLOB DB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
scole_add_test_suite(db_tests SOURCES ${DB_TEST_SOURCES} LIBS scole_db
                     PROPERTIES FIXTURES_REQUIRED db_pg ENVIRONMENT SCOLE_TEST_PG_URL_FILE=${DB_PG_URL_FILE})
add_test(NAME db_pg_cluster_start COMMAND bash ${SCOLE_SOURCE_DIR}/tests/pg_cluster.sh fixture-start ${DB_PG_URL_FILE})
set_tests_properties(db_pg_cluster_start PROPERTIES FIXTURES_SETUP db_pg TIMEOUT 120)
add_test(NAME db_pg_cluster_stop COMMAND bash ${SCOLE_SOURCE_DIR}/tests/pg_cluster.sh fixture-stop ${DB_PG_URL_FILE})
set_tests_properties(db_pg_cluster_stop PROPERTIES FIXTURES_CLEANUP db_pg TIMEOUT 120)
