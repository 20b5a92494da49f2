# CLI smoke tests: the crowdsynth binary run as a user would, checking exit codes and messages.
set(CLI $<TARGET_FILE:crowdsynth>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
set(DATA ${PROJECT_SOURCE_DIR}/tests/data)
set(SCRATCH ${PROJECT_BINARY_DIR}/test_scratch/cli)
set(LVP "VK_DRIVER_FILES=${CROWDSYNTH_LAVAPIPE_ICD}")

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
add_test(NAME cli/render_3_frames COMMAND ${EXPECT} 0 "wrote 3 frames" ${LVP} CROWDSYNTH_VALIDATION=1 --
         ${CLI} render --bvh ${DATA}/synthetic_walk.bvh --count 4 --frames 3 --width 320 --height 180
         --out ${SCRATCH}/three)
add_test(NAME cli/render_3_frames_files COMMAND sh -c
         "test $(ls ${SCRATCH}/three/frame_0000[0-2].png | wc -l) -eq 3 && test -z \"$(ls ${SCRATCH}/three | grep -v '^frame_0000[0-2].png$')\"")
set_tests_properties(cli/render_3_frames_files PROPERTIES DEPENDS cli/render_3_frames)

# Learner bad input: every config of tests/bad_inputs/learn/ exits 2 with its one-line message and
# leaves no model file (learn_bad_inputs.sh); output folders are checked before the run.
set(LEARN_BAD ${PROJECT_SOURCE_DIR}/tests/bad_inputs/learn)
add_test(NAME cli/learn_bad_inputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/learn_bad_inputs.sh ${CLI} ${LEARN_BAD}
         ${SCRATCH}/learn_bad)
cli_test(learn_missing_config 2 "--config.*no_such\\.json" -- ${CLI} learn --config ${SCRATCH}/no_such.json)
cli_test(learn_missing_mocap 2 "mocap folder .*/no_such_mocap does not exist" -- ${CLI} learn
         --config ${LEARN_BAD}/walk_in_place_clip.json --mocap ${SCRATCH}/no_such_mocap)
cli_test(learn_unwritable_out 2 "--out: cannot write to .*synthetic_walk\\.bvh.*is not a folder" -- ${CLI} learn
         --config ${LEARN_BAD}/walk_in_place_clip.json --mocap ${LEARN_BAD} --out ${DATA}/synthetic_walk.bvh/m.csm)
cli_test(learn_unwritable_report 2 "--report: cannot write to" -- ${CLI} learn
         --config ${LEARN_BAD}/walk_in_place_clip.json --mocap ${LEARN_BAD} --out ${SCRATCH}/learn_report_unwritable.csm
         --report ${DATA}/synthetic_walk.bvh/report)
