# libFuzzer targets, one per input format (UWB_FUZZ=ON with clang; tests/fuzz/run.sh builds and runs them).
# Each links only the library its reader lives in. The libraries are built with -fsanitize=fuzzer-no-link
# (top-level CMakeLists.txt), so libFuzzer sees their coverage.
function(uwb_add_fuzz_target name lib)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${lib})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

uwb_add_fuzz_target(fuzz_scene uwb::sim)
uwb_add_fuzz_target(fuzz_layout_files uwb::sim)
uwb_add_fuzz_target(fuzz_measurement_csv uwb::core)
uwb_add_fuzz_target(fuzz_model uwb::model)
uwb_add_fuzz_target(fuzz_linktrack_stream uwb::core)
uwb_add_fuzz_target(fuzz_linktrack_sidecar uwb::io)
uwb_add_fuzz_target(fuzz_experiment_config uwb::io)
uwb_add_fuzz_target(fuzz_recipe uwb::io)
uwb_add_fuzz_target(fuzz_mcap uwb::io)
