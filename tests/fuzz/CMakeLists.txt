# libFuzzer targets (configure with the fuzz preset: clang, -fsanitize=fuzzer-no-link,
# address, undefined); tests/fuzz/run_fuzzers.sh runs them on the corpora here.
foreach(target dzt scenario csv tum)
  add_executable(fuzz_${target} ${target}_fuzz.cc)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  trisense_warnings(fuzz_${target})
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
target_link_libraries(fuzz_dzt PRIVATE trisense_core_io)
target_link_libraries(fuzz_csv PRIVATE trisense_core_io)
target_link_libraries(fuzz_tum PRIVATE trisense_core_io)
target_link_libraries(fuzz_scenario PRIVATE trisense_sim_scenario)
add_custom_target(fuzzers DEPENDS fuzz_dzt fuzz_scenario fuzz_csv fuzz_tum)
