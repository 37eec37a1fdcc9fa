# scole_api: job specs and results as JSON, validation, error bodies, OpenAPI.
file(GLOB_RECURSE API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(scole_api STATIC ${API_SOURCES})
target_include_directories(scole_api PUBLIC ${SCOLE_SOURCE_DIR})
target_link_libraries(scole_api PUBLIC scole_engine nlohmann_json::nlohmann_json)
target_compile_definitions(scole_api PUBLIC SCOLE_VERSION="${SCOLE_VERSION}")
