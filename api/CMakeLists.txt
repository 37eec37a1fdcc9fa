# scole_api: job specs and results as JSON, validation, error bodies, OpenAPI.
file(GLOB_RECURSE API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(scole_api STATIC ${API_SOURCES})
target_include_directories(scole_api PUBLIC ${SCOLE_SOURCE_DIR})
target_link_libraries(scole_api PUBLIC scole_engine nlohmann_json::nlohmann_json)
target_compile_definitions(scole_api PUBLIC SCOLE_VERSION="${SCOLE_VERSION}")

# The paper's reference values are compiled in, so the binary (and the Docker image)
# always serves the same numbers the validation report compares against.
set(PAPER_VALUES_JSON ${SCOLE_SOURCE_DIR}/docs/reference/paper-values.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PAPER_VALUES_JSON})
file(READ ${PAPER_VALUES_JSON} PAPER_VALUES_TEXT)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/paper_values.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_values.inc @ONLY)
target_include_directories(scole_api PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
