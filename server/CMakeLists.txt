# scole_server: HTTP routes, job queue and worker pool (library), and the `scole` executable.
# The CLI subcommands live in cli_*.cpp (one file each), compiled into the executable only.
file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
list(REMOVE_ITEM SERVER_SOURCES ${CLI_SOURCES})

add_library(scole_server STATIC ${SERVER_SOURCES})
target_include_directories(scole_server PUBLIC ${SCOLE_SOURCE_DIR})
target_link_libraries(scole_server PUBLIC scole_api scole_db PkgConfig::HTTPLIB PkgConfig::MATIO ZLIB::ZLIB spdlog::spdlog CLI11::CLI11 Threads::Threads)
# Fallback for --web when it is not given: the source tree's web/ folder.
target_compile_definitions(scole_server PUBLIC SCOLE_DEFAULT_WEB_DIR="${SCOLE_SOURCE_DIR}/web")

add_executable(scole ${CLI_SOURCES})
target_link_libraries(scole PRIVATE scole_server)
