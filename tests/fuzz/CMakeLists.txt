# libFuzzer targets, one executable per parser (CROWDSYNTH_FUZZ=ON, clang only; the top level
# then compiles everything with -fsanitize=fuzzer-no-link,address,undefined). Each runs with
# tests/fuzz/corpus/<target>/ as its seed corpus: tools/fuzz [seconds] builds build-fuzz/ and
# runs them all. `fuzz_all` builds every target and nothing else.
set(CROWDSYNTH_FUZZ_TARGETS)
function(crowdsynth_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} crowdsynth_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  set(CROWDSYNTH_FUZZ_TARGETS ${CROWDSYNTH_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

crowdsynth_fuzz_target(fuzz_bvh crowdsynth_core)
crowdsynth_fuzz_target(fuzz_model_file crowdsynth_core)
crowdsynth_fuzz_target(fuzz_scene crowdsynth_core)
crowdsynth_fuzz_target(fuzz_gltf crowdsynth_core)
crowdsynth_fuzz_target(fuzz_state crowdsynth_core)
crowdsynth_fuzz_target(fuzz_character crowdsynth_core)
crowdsynth_fuzz_target(fuzz_learn_config crowdsynth_learn)
crowdsynth_fuzz_target(fuzz_cli crowdsynth_app)
# The script reader (src/app/viewer/view_script.cpp) from the viewer's library, not the whole app.
crowdsynth_fuzz_target(fuzz_view_script crowdsynth_viewer)
add_custom_target(fuzz_all DEPENDS ${CROWDSYNTH_FUZZ_TARGETS})
