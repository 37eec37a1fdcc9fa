# scole_engine: the physics. No HTTP, no SQL, no JSON.
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(scole_engine STATIC ${ENGINE_SOURCES})
target_include_directories(scole_engine PUBLIC ${SCOLE_SOURCE_DIR})
# Spectra (libspectra-dev) is header-only and ships no CMake config; it lives in /usr/include.
# GLPK (libglpk-dev) solves the sampled minimum-time maneuver's linear program; it ships no
# CMake config or pkg-config file.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
target_include_directories(scole_engine PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(scole_engine PUBLIC Eigen3::Eigen SUNDIALS::cvode SUNDIALS::nvecserial Threads::Threads ${GLPK_LIBRARY})
