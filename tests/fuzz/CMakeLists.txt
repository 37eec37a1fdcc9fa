# The fuzz target of the job-spec path (POST /api/jobs body -> json::parse -> api::normalize_spec),
# tests/fuzz/spec_fuzz.cpp, built two ways:
#  - in the test suite (g++, normal and ASan builds): spec_fuzz_replay runs the seed corpus once
#    (CTest fuzz_spec_corpus), fuzz_seed_corpus checks that the corpus covers every example and
#    scenario of /api/presets (fuzz_seed_corpus_current), and fuzz_spec_smoke runs the libFuzzer
#    binary of build-fuzz/ for a fixed number of inputs through scripts/fuzz.sh (skipped, exit 77,
#    without clang or without a build-fuzz/; scripts/test.sh builds it first);
#  - in the fuzz build (clang++, `cmake --preset fuzz`, SCOLE_BUILD_FUZZ=ON): spec_fuzz, the
#    libFuzzer binary, with only scole_api and scole_engine compiled (the engine uninstrumented).
set(SCOLE_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

if(SCOLE_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SCOLE_BUILD_FUZZ=ON needs clang++ for libFuzzer: use `cmake --preset fuzz` (scripts/fuzz.sh)")
  endif()
  # Coverage + ASan + UBSan only where the target's inputs go: the fuzz target (with the
  # nlohmann parser it instantiates) and scole_api (normalize). The engine is linked but hardly
  # run by normalize, so it is compiled plain and without debug info, which makes this build a
  # fraction of a sanitized build of everything (README.md, "Sanitizers and fuzzing").
  set(SCOLE_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_compile_options(scole_api PRIVATE ${SCOLE_FUZZ_FLAGS})
  target_compile_options(scole_engine PRIVATE -O0 -g0)
  add_executable(spec_fuzz spec_fuzz.cpp)
  target_compile_options(spec_fuzz PRIVATE ${SCOLE_FUZZ_FLAGS})
  target_link_libraries(spec_fuzz PRIVATE scole_api)
  target_link_options(spec_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

if(SCOLE_BUILD_TESTS)
  add_executable(spec_fuzz_replay spec_fuzz.cpp replay_main.cpp)
  target_link_libraries(spec_fuzz_replay PRIVATE scole_api)
  add_test(NAME fuzz_spec_corpus COMMAND spec_fuzz_replay ${SCOLE_FUZZ_CORPUS})
  set_tests_properties(fuzz_spec_corpus PROPERTIES TIMEOUT 300)

  add_executable(fuzz_seed_corpus seed_corpus.cpp)
  target_link_libraries(fuzz_seed_corpus PRIVATE scole_api)
  add_test(NAME fuzz_seed_corpus_current COMMAND fuzz_seed_corpus --check ${SCOLE_FUZZ_CORPUS})
  set_tests_properties(fuzz_seed_corpus_current PROPERTIES TIMEOUT 60)

  # The libFuzzer run itself; label `fuzz` so that scripts/sanitize.sh leaves it out (the fuzz
  # binary is instrumented by its own build, the same whichever suite starts it).
  add_test(NAME fuzz_spec_smoke COMMAND bash ${SCOLE_SOURCE_DIR}/scripts/fuzz.sh smoke)
  # COST: start it first, so that its half minute overlaps the other tests instead of trailing them.
  set_tests_properties(fuzz_spec_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS fuzz COST 1000)
endif()
