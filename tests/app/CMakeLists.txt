# CLI smoke tests: the crowdsynth binary run as a user would, checking exit codes and messages.
set(CLI $<TARGET_FILE:crowdsynth>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
set(DATA ${PROJECT_SOURCE_DIR}/tests/data)
set(SCRATCH ${PROJECT_BINARY_DIR}/test_scratch/cli)
# Every CLI run is pinned to lavapipe with validation and synchronization validation on (render
# exits 1 on any validation message).
set(LVP "VK_DRIVER_FILES=${CROWDSYNTH_LAVAPIPE_ICD}" "CROWDSYNTH_VALIDATION=sync")

function(cli_test name code regex)
  add_test(NAME cli/${name} COMMAND ${EXPECT} ${code} ${regex} ${LVP} ${ARGN})
endfunction()

cli_test(help 0 "render.*Render a crowd" -- ${CLI} --help)
cli_test(render_help 0 "--count" -- ${CLI} render --help)
cli_test(version 0 "crowdsynth [0-9]+\\.[0-9]+" -- ${CLI} --version)
cli_test(no_subcommand 2 "subcommand" -- ${CLI})
cli_test(unknown_flag 2 "--bogus" -- ${CLI} render --bogus)
cli_test(unknown_subcommand 2 "frobnicate" -- ${CLI} frobnicate)
cli_test(bad_count 2 "--count" -- ${CLI} render --bvh ${DATA}/synthetic_walk.bvh --count 0)
cli_test(bad_samples 2 "--samples" -- ${CLI} render --bvh ${DATA}/synthetic_walk.bvh --samples 3)
cli_test(missing_bvh 2 "does not exist" -- ${CLI} render --bvh ${SCRATCH}/no_such_file.bvh)
cli_test(malformed_bvh 2 "truncated_motion\\.bvh:[0-9]+:" -- ${CLI} render --bvh
         ${PROJECT_SOURCE_DIR}/tests/bad_inputs/bvh/truncated_motion.bvh --out ${SCRATCH}/malformed)
cli_test(unwritable_out 1 "cannot create output folder" -- ${CLI} render --bvh ${DATA}/synthetic_walk.bvh
         --out /proc/crowdsynth_cannot_write_here --frames 1)
cli_test(info 0 "llvmpipe" -- ${CLI} info)
cli_test(no_vulkan_device 1 "no Vulkan (driver|device)" VK_DRIVER_FILES=/nonexistent/icd.json -- ${CLI} info)
cli_test(render_no_device 1 "no Vulkan (driver|device)" VK_DRIVER_FILES=/nonexistent/icd.json -- ${CLI}
         render --bvh ${DATA}/synthetic_walk.bvh --frames 1 --out ${SCRATCH}/nodevice)

# Three frames end to end, with validation on; then the folder must hold exactly three PNGs.
add_test(NAME cli/render_3_frames COMMAND ${EXPECT} 0 "wrote 3 frames" ${LVP} --
         ${CLI} render --bvh ${DATA}/synthetic_walk.bvh --count 4 --frames 3 --width 320 --height 180
         --out ${SCRATCH}/three)
add_test(NAME cli/render_3_frames_files COMMAND sh -c
         "test $(ls ${SCRATCH}/three/frame_0000[0-2].png | wc -l) -eq 3 && test -z \"$(ls ${SCRATCH}/three | grep -v '^frame_0000[0-2].png$')\"")
set_tests_properties(cli/render_3_frames_files PROPERTIES DEPENDS cli/render_3_frames)

# Scenes: simulate runs and writes metrics; bad scenes exit 2 naming file and field; the same
# scene renders identical frames twice (determinism).
set(SCENES ${PROJECT_SOURCE_DIR}/assets/scenes)
cli_test(simulate_help 0 "--metrics" -- ${CLI} simulate --help)
cli_test(simulate_folk_dance 0 "order parameter: final" -- ${CLI} simulate --scene ${SCENES}/folk-dance.json
         --seconds 3 --metrics ${SCRATCH}/folk_metrics.json)
add_test(NAME cli/simulate_metrics_file COMMAND sh -c "grep -q '\"order_parameter\"' ${SCRATCH}/folk_metrics.json")
set_tests_properties(cli/simulate_metrics_file PROPERTIES DEPENDS cli/simulate_folk_dance)
cli_test(simulate_bad_scene 2 "unknown_style\\.json: groups\\[0\\]\\.style: unknown style 'happy'" -- ${CLI} simulate
         --scene ${PROJECT_SOURCE_DIR}/tests/bad_inputs/scene/unknown_style.json)
cli_test(render_bad_scene 2 "truncated\\.json:1:[0-9]+: invalid JSON" -- ${CLI} render
         --scene ${PROJECT_SOURCE_DIR}/tests/bad_inputs/scene/truncated.json --frames 1 --out ${SCRATCH}/badscene)
cli_test(render_bvh_and_scene 2 "cannot be combined" -- ${CLI} render --bvh ${DATA}/synthetic_walk.bvh
         --scene ${SCENES}/folk-dance.json --frames 1 --out ${SCRATCH}/both)
foreach(run a b)
  add_test(NAME cli/render_scene_${run} COMMAND ${EXPECT} 0 "wrote 3 frames" ${LVP} -- ${CLI} render
           --scene ${SCENES}/folk-dance.json --frames 3 --width 160 --height 96 --samples 1 --out ${SCRATCH}/scene_${run})
endforeach()
add_test(NAME cli/render_scene_deterministic COMMAND sh -c
         "for f in 00000 00001 00002; do cmp ${SCRATCH}/scene_a/frame_$f.png ${SCRATCH}/scene_b/frame_$f.png || exit 1; done")
set_tests_properties(cli/render_scene_deterministic PROPERTIES DEPENDS "cli/render_scene_a;cli/render_scene_b")
cli_test(render_default_scene 0 "scene default \\(20" -- ${CLI} render --frames 2 --width 160 --height 96
         --samples 1 --out ${SCRATCH}/default_scene)

# Determinism across lavapipe thread counts: the same scene (GPU animation and culling, 4x MSAA)
# rendered with LP_NUM_THREADS=1, 2 and 4 must give byte-identical PNGs. The culling pass fills
# the per-LOD visible lists with atomics, so the draw order of instances varies between runs; the
# image must not (opaque, depth-tested geometry).
foreach(threads 1 2 4)
  add_test(NAME cli/render_lp_threads_${threads} COMMAND ${EXPECT} 0 "wrote 3 frames" ${LVP}
           LP_NUM_THREADS=${threads} -- ${CLI} render --scene ${SCENES}/crossing.json --frames 3 --width 192
           --height 108 --samples 4 --out ${SCRATCH}/lp_threads_${threads})
endforeach()
add_test(NAME cli/render_lp_threads_identical COMMAND sh -c
         "for f in 00000 00001 00002; do for t in 2 4; do cmp ${SCRATCH}/lp_threads_1/frame_$f.png ${SCRATCH}/lp_threads_$t/frame_$f.png || exit 1; done; done")
set_tests_properties(cli/render_lp_threads_identical PROPERTIES
  DEPENDS "cli/render_lp_threads_1;cli/render_lp_threads_2;cli/render_lp_threads_4")

# Malformed model files (tests/bad_inputs/model, EXPECTED.txt: file, text, defect): each is one
# error line naming the file, exit 2, and no output folder.
set(BAD_MODELS ${PROJECT_SOURCE_DIR}/tests/bad_inputs/model)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BAD_MODELS}/EXPECTED.txt)
file(STRINGS ${BAD_MODELS}/EXPECTED.txt bad_model_rows REGEX "^[^#]")
foreach(row ${bad_model_rows})
  string(REPLACE "\t" ";" fields "${row}")
  list(GET fields 0 file)
  list(GET fields 1 text)
  get_filename_component(stem ${file} NAME_WE)
  add_test(NAME cli/bad_model_${stem} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_bad_model.sh ${CLI}
           ${BAD_MODELS}/${file} "${text}" ${SCRATCH}/bad_model_${stem})
  set_tests_properties(cli/bad_model_${stem} PROPERTIES ENVIRONMENT "${LVP}")
endforeach()
crowdsynth_sanitizer_env()
