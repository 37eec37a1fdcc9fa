# scole_engine: the physics. No HTTP, no SQL, no JSON.
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(scole_engine STATIC ${ENGINE_SOURCES})
target_include_directories(scole_engine PUBLIC ${SCOLE_SOURCE_DIR})
# Spectra (libspectra-dev) is header-only and ships no CMake config; it lives in /usr/include.
target_link_libraries(scole_engine PUBLIC Eigen3::Eigen SUNDIALS::cvode SUNDIALS::nvecserial Threads::Threads)
