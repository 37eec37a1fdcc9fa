# Server tests: a real server on an ephemeral loopback port, a real SQLite file in a temp
# folder, and the built `scole` binary (CLI errors, kill -9 recovery).
file(GLOB SERVER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
scole_add_test_suite(server_tests SOURCES ${SERVER_TEST_SOURCES} LIBS scole_server)
target_compile_definitions(server_tests PRIVATE SCOLE_EXE="$<TARGET_FILE:scole>")
add_dependencies(server_tests scole)

# No Docker engine runs here: check statically that the Dockerfile installs exactly
# scripts/debian-packages.txt and that its runtime stage has what `scole serve` needs.
add_test(NAME dockerfile_check COMMAND bash ${SCOLE_SOURCE_DIR}/scripts/check-dockerfile.sh ${SCOLE_SOURCE_DIR} $<TARGET_FILE:scole>)

# No container engine or cluster either: deploy/ (compose, Kubernetes) checked statically, every
# scole flag in it against the built binary's --help; skipped (77) without python3-yaml.
add_test(NAME deploy_check COMMAND python3 ${SCOLE_SOURCE_DIR}/scripts/check-deploy.py ${SCOLE_SOURCE_DIR} $<TARGET_FILE:scole>)
set_tests_properties(deploy_check PROPERTIES SKIP_RETURN_CODE 77)

# The state-space .mat read back by an independent reader (SciPy's loadmat) and checked against
# a NumPy static solve and eigensolution; skipped (77) without SciPy.
add_test(NAME state_space_mat_scipy
         COMMAND sh ${SCOLE_SOURCE_DIR}/tests/server/state_space_mat_check.sh $<TARGET_FILE:scole> ${CMAKE_CURRENT_BINARY_DIR}/state_space_mat)
set_tests_properties(state_space_mat_scipy PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Issue 15: one API process and three `scole worker`s on a throwaway PostgreSQL, a 500-case study,
# one worker killed with SIGKILL mid-run: every case finished exactly once. Skipped (77) without
# PostgreSQL (scripts/setup.sh --tests installs it).
add_test(NAME pg_workers_kill
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/pg_workers_kill_test.py $<TARGET_FILE:scole> ${SCOLE_SOURCE_DIR}/tests/pg_cluster.sh)
set_tests_properties(pg_workers_kill PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
