# CLI smoke tests: the crowdsynth binary run as a user would, checking exit codes and messages.
set(CLI $<TARGET_FILE:crowdsynth>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
set(DATA ${PROJECT_SOURCE_DIR}/tests/data)
set(SCRATCH ${PROJECT_BINARY_DIR}/test_scratch/cli)
# Created at configure time: tests write into it in any order (ctest -j), and a fresh build has none.
file(MAKE_DIRECTORY ${SCRATCH})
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

# Three frames end to end, with validation on; then the folder must hold exactly three PNGs
# (and render.json, the settings --resume checks).
add_test(NAME cli/render_3_frames COMMAND ${EXPECT} 0 "wrote 3 frames" ${LVP} --
         ${CLI} render --bvh ${DATA}/synthetic_walk.bvh --count 4 --frames 3 --width 320 --height 180
         --out ${SCRATCH}/three)
add_test(NAME cli/render_3_frames_files COMMAND sh -c
         "test $(ls ${SCRATCH}/three/frame_0000[0-2].png | wc -l) -eq 3 && test -z \"$(ls ${SCRATCH}/three | grep -v -e '^frame_0000[0-2].png$' -e '^render.json$')\"")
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

# export-bvh: a synthesized walk as BVH (the round trip itself is tests/anim/synthesized_walk_test).
cli_test(export_bvh 0 "wrote .*walk\\.bvh \\(36 frames at 24 fps, style angry, oscillator drive\\)" -- ${CLI}
         export-bvh --out ${SCRATCH}/walk.bvh --style angry --seconds 1.5 --fps 24)
add_test(NAME cli/export_bvh_file COMMAND sh -c
         "grep -q '^ROOT pelvis' ${SCRATCH}/walk.bvh && grep -q '^Frames: 36$' ${SCRATCH}/walk.bvh && grep -q '^Frame Time: 0.041666667$' ${SCRATCH}/walk.bvh && test $(sed -n '/^Frame Time/,$p' ${SCRATCH}/walk.bvh | wc -l) -eq 37")
set_tests_properties(cli/export_bvh_file PROPERTIES DEPENDS cli/export_bvh)
cli_test(export_bvh_reimports 0 "wrote 1 frames" -- ${CLI} render --bvh ${SCRATCH}/walk.bvh --count 1 --frames 1
         --width 64 --height 64 --out ${SCRATCH}/export_reimport)
set_tests_properties(cli/export_bvh_reimports PROPERTIES DEPENDS cli/export_bvh)
cli_test(export_bvh_blend_phase 0 "blend straight=0.5,rushed=1.5, phase drive" -- ${CLI} export-bvh
         --out ${SCRATCH}/blend.bvh --blend straight=0.5,rushed=1.5 --drive phase --seconds 0.5)
cli_test(export_bvh_unknown_style 2 "unknown style 'sad' \\(the model has: straight, " -- ${CLI} export-bvh
         --out ${SCRATCH}/bad.bvh --style sad)
cli_test(export_bvh_blend_unknown_style 2 "unknown style 'sad'" -- ${CLI} export-bvh --out ${SCRATCH}/bad.bvh
         --blend straight=1,sad=1)
cli_test(export_bvh_blend_syntax 2 "--blend: 'straight' is not name=weight" -- ${CLI} export-bvh
         --out ${SCRATCH}/bad.bvh --blend straight)
cli_test(export_bvh_blend_negative 2 "--blend: weight '-1' of style 'angry' is not a finite number >= 0" -- ${CLI}
         export-bvh --out ${SCRATCH}/bad.bvh --blend straight=1,angry=-1)
cli_test(export_bvh_blend_zero 2 "--blend: the weights sum to 0" -- ${CLI} export-bvh --out ${SCRATCH}/bad.bvh
         --blend straight=0)
cli_test(export_bvh_blend_twice 2 "--blend: style 'angry' is given twice" -- ${CLI} export-bvh
         --out ${SCRATCH}/bad.bvh --blend angry=1,angry=2)
cli_test(export_bvh_style_and_blend 2 "excludes" -- ${CLI} export-bvh --out ${SCRATCH}/bad.bvh --style angry
         --blend straight=1)
cli_test(export_bvh_seconds_zero 2 "--seconds: must be a positive number of seconds, got 0" -- ${CLI} export-bvh
         --out ${SCRATCH}/bad.bvh --seconds 0)
cli_test(export_bvh_seconds_negative 2 "--seconds: must be a positive number of seconds, got -3" -- ${CLI}
         export-bvh --out ${SCRATCH}/bad.bvh --seconds -3)
cli_test(export_bvh_bad_drive 2 "--drive" -- ${CLI} export-bvh --out ${SCRATCH}/bad.bvh --drive spline)
cli_test(export_bvh_no_out 2 "--out is required" -- ${CLI} export-bvh)
cli_test(export_bvh_missing_folder 2 "--out: cannot write .*/no_such_folder/x\\.bvh: .* is not an existing folder"
         -- ${CLI} export-bvh --out ${SCRATCH}/no_such_folder/x.bvh)
cli_test(export_bvh_unwritable 2 "--out: cannot write /proc/" -- ${CLI} export-bvh --out /proc/crowdsynth_walk.bvh)
add_test(NAME cli/export_bvh_bad_left_nothing COMMAND sh -c "! test -e ${SCRATCH}/bad.bvh")
set_tests_properties(cli/export_bvh_bad_left_nothing PROPERTIES DEPENDS
  "cli/export_bvh_unknown_style;cli/export_bvh_blend_unknown_style;cli/export_bvh_blend_syntax;cli/export_bvh_blend_negative;cli/export_bvh_blend_zero;cli/export_bvh_blend_twice;cli/export_bvh_style_and_blend;cli/export_bvh_seconds_zero;cli/export_bvh_seconds_negative;cli/export_bvh_bad_drive")

# The learner end to end on a tiny synthetic clip, then export-bvh from the model it wrote.
cli_test(learn_smoke 0 "wrote .*learn_smoke\\.csm \\([0-9]+ bytes, 1 styles, 2 sources, 7 learned DOFs\\)" -- ${CLI}
         learn --config ${DATA}/learn_smoke.json --mocap ${DATA} --out ${SCRATCH}/learn_smoke.csm)
cli_test(learn_smoke_export 0 "wrote .*learn_smoke\\.bvh \\(10 frames at 20 fps, style legs, oscillator drive\\)" --
         ${CLI} export-bvh --model ${SCRATCH}/learn_smoke.csm --out ${SCRATCH}/learn_smoke.bvh --seconds 0.5 --fps 20)
set_tests_properties(cli/learn_smoke_export PROPERTIES DEPENDS cli/learn_smoke)

# Video output (--video): the stream ffprobe reads back, and clear failures without ffmpeg or
# when it fails; each leaves nothing half-written. Bad combinations exit 2 before any work.
foreach(case stream no_ffmpeg ffmpeg_fails)
  add_test(NAME cli/render_video_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_video.sh ${case} ${CLI}
           ${SCRATCH} ${SCENES}/folk-dance.json)
  set_tests_properties(cli/render_video_${case} PROPERTIES ENVIRONMENT "${LVP}"
                       SKIP_RETURN_CODE 77)
endforeach()
cli_test(render_video_odd_size 2 "even --width and --height" -- ${CLI} render --width 321 --height 180
         --frames 1 --video ${SCRATCH}/odd.mp4)
cli_test(render_video_bad_extension 2 "unsupported extension '\\.avi'" -- ${CLI} render --frames 1
         --video ${SCRATCH}/clip.avi)
cli_test(render_video_and_resume 2 "--video and --resume cannot be combined" -- ${CLI} render --frames 1
         --video ${SCRATCH}/clip.mp4 --resume)

# Interrupts and --resume: SIGINT/SIGTERM/SIGKILL mid-run leave only complete PNGs, and resuming
# reproduces the uninterrupted sequence byte for byte.
add_test(NAME cli/render_interrupt_reference COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_interrupt.sh reference
         ${CLI} ${SCRATCH} ${SCENES}/folk-dance.json)
foreach(case sigint sigterm sigkill)
  add_test(NAME cli/render_interrupt_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_interrupt.sh ${case}
           ${CLI} ${SCRATCH} ${SCENES}/folk-dance.json)
  set_tests_properties(cli/render_interrupt_${case} PROPERTIES DEPENDS cli/render_interrupt_reference)
endforeach()
set_tests_properties(cli/render_interrupt_reference cli/render_interrupt_sigint cli/render_interrupt_sigterm
                     cli/render_interrupt_sigkill PROPERTIES ENVIRONMENT "${LVP}")
# Resuming checks the folder's render.json: another size, or a folder without one, is refused.
cli_test(render_resume_other_settings 2 "was rendered with width = 96, this run has 128" -- ${CLI} render
         --scene ${SCENES}/folk-dance.json --frames 200 --width 128 --height 64 --samples 1
         --out ${SCRATCH}/interrupt_reference --resume)
set_tests_properties(cli/render_resume_other_settings PROPERTIES DEPENDS cli/render_interrupt_reference)
cli_test(render_resume_no_manifest 2 "render\\.json not found" -- ${CLI} render --frames 2 --width 96 --height 64
         --out ${SCRATCH}/resume_empty --resume)
cli_test(render_resume_complete 0 "nothing to resume: all 300 frames" -- ${CLI} render --scene
         ${SCENES}/folk-dance.json --frames 300 --width 96 --height 64 --samples 1 --png-threads 1
         --out ${SCRATCH}/interrupt_reference --resume)
set_tests_properties(cli/render_resume_complete PROPERTIES DEPENDS cli/render_interrupt_reference)

# simulate on the GPU animation (lavapipe, validation on): metrics come out, the jerk is
# reported as not measured.
cli_test(simulate_gpu_animation 0 "max joint jerk not measured" -- ${CLI} simulate
         --scene ${SCENES}/folk-dance.json --seconds 2 --animation gpu --metrics ${SCRATCH}/folk_gpu_metrics.json)
add_test(NAME cli/simulate_gpu_metrics_file COMMAND sh -c
         "grep -q '\"max_joint_jerk\": null' ${SCRATCH}/folk_gpu_metrics.json && grep -q '\"contact_events\"' ${SCRATCH}/folk_gpu_metrics.json")
set_tests_properties(cli/simulate_gpu_metrics_file PROPERTIES DEPENDS cli/simulate_gpu_animation)
cli_test(simulate_bad_animation 2 "--animation" -- ${CLI} simulate --animation vulkan)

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
# Characters (docs/characters.md): a scene whose group names a broken character file or an unknown
# built-in exits 2 naming the scene, the group and the problem; characters need the GPU animation;
# with the shared KayKit Knight present, the knights scene renders and is deterministic.
cli_test(render_bad_character 2
         "bad_character_scene\\.json: groups\\[0\\]\\.character: .*topology_mismatch\\.json: mismatched rest pose topology"
         -- ${CLI} render --scene ${DATA}/bad_character_scene.json --frames 1 --width 64 --height 48 --out ${SCRATCH}/badchar)
cli_test(render_unknown_character 2 "groups\\[0\\]\\.character: unknown built-in character 'dragon'"
         -- ${CLI} render --scene ${DATA}/unknown_character_scene.json --frames 1 --width 64 --height 48
         --out ${SCRATCH}/unknownchar)
cli_test(render_character_cpu_animation 2 "characters other than the procedural humanoid need --animation gpu"
         -- ${CLI} render --scene ${SCENES}/knights.json --animation cpu --frames 1 --width 64 --height 48
         --out ${SCRATCH}/knights_cpu)
if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/mocap/kaykit-adventurers/Knight.glb)
  foreach(run a b)
    add_test(NAME cli/render_knights_${run} COMMAND ${EXPECT} 0 "wrote 3 frames" ${LVP} -- ${CLI} render
             --scene ${SCENES}/knights.json --frames 3 --width 160 --height 120 --samples 1 --out ${SCRATCH}/knights_${run})
  endforeach()
  add_test(NAME cli/render_knights_deterministic COMMAND sh -c
           "for f in 00000 00001 00002; do cmp ${SCRATCH}/knights_a/frame_$f.png ${SCRATCH}/knights_b/frame_$f.png || exit 1; done")
  set_tests_properties(cli/render_knights_deterministic PROPERTIES DEPENDS "cli/render_knights_a;cli/render_knights_b")
endif()

crowdsynth_sanitizer_env()

