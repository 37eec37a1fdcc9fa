# scole_db: the job store (jobs, results, schema migrations) on SQLite (the embedded default) or
# PostgreSQL (libpq, for many hosts). A leaf: it includes nothing from api/ or engine/ (specs and
# results are text to it), so db_tests link no physics.
find_package(ZLIB REQUIRED)  # results are stored gzip-compressed (db/gzip.hpp)
find_package(PostgreSQL REQUIRED)  # libpq (Debian libpq-dev)
file(GLOB DB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(scole_db STATIC ${DB_SOURCES})
target_include_directories(scole_db PUBLIC ${SCOLE_SOURCE_DIR})
target_link_libraries(scole_db PUBLIC SQLite::SQLite3 ZLIB::ZLIB PostgreSQL::PostgreSQL Threads::Threads)
