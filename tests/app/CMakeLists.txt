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
# Floating-point flags refuse NaN and infinities (CLI11's Range lets NaN through), and a BVH
# frame time outside [0.0001, 10] s is refused at its line (a denormal one crashed the sampler).
cli_test(render_fps_nan 2 "--fps: value nan not a finite number in \\[1, 1000\\]" -- ${CLI} render
         --bvh ${DATA}/synthetic_walk.bvh --fps nan --frames 1 --out ${SCRATCH}/fps_nan)
cli_test(export_bvh_fps_nan 2 "--fps: value nan not a finite number" -- ${CLI} export-bvh --style angry
         --fps nan --out ${SCRATCH}/fps_nan.bvh)
cli_test(export_gltf_fps_inf 2 "--fps: value inf not a finite number" -- ${CLI} export-gltf --style angry
         --fps inf --out ${SCRATCH}/fps_inf.glb)
cli_test(simulate_seconds_nan 2 "--seconds: value nan not a finite number" -- ${CLI} simulate --seconds nan)
cli_test(render_denormal_frame_time 2 "denormal_frame_time\\.bvh:27: Frame Time must be in \\[0\\.0001, 10\\] seconds"
         -- ${CLI} render --bvh ${PROJECT_SOURCE_DIR}/tests/bad_inputs/bvh/denormal_frame_time.bvh --frames 2
         --out ${SCRATCH}/denormal_frame_time)
# Crowds over the device's storage-buffer range are refused on every path before anything is
# written, the message naming --count (lavapipe: 128 MiB, 116,508 characters of 24 joints).
cli_test(render_styles_count_over_limit 2 "--count 116509: at most 116508 characters fit" -- ${CLI} render
         --styles angry --count 116509 --frames 1 --out ${SCRATCH}/count_over_limit)
cli_test(render_bvh_count_over_limit 2 "--count 200000: at most [0-9]+ characters fit" -- ${CLI} render
         --bvh ${DATA}/synthetic_walk.bvh --count 200000 --frames 1 --out ${SCRATCH}/count_over_limit)
cli_test(render_scene_count_names_the_flag 2 "--count 200000: [0-9]+ characters need a [0-9]+ MiB buffer" -- ${CLI} render
         --count 200000 --frames 1 --out ${SCRATCH}/count_over_limit)
# Inputs that are not regular files are refused before any read, one line each (a FIFO blocked
# forever, /dev/zero was read until memory ran out).
cli_test(simulate_scene_is_a_device 2 "/dev/zero: the scene file is a character device, not a regular file" --
         ${CLI} simulate --scene /dev/zero)
cli_test(learn_config_is_a_device 2 "/dev/zero: the learner config is a character device" -- ${CLI} learn
         --config /dev/zero --mocap ${PROJECT_SOURCE_DIR}/tests/bad_inputs/learn)
cli_test(render_model_is_a_device 2 "/dev/zero: the model file is a character device" -- ${CLI} render
         --model /dev/zero --frames 1 --out ${SCRATCH}/model_device)
cli_test(view_script_is_a_device 2 "/dev/zero: the script is a character device" DISPLAY= -- ${CLI} view
         --frames 1 --script /dev/zero)
cli_test(scene_character_is_a_device 2 "groups\\[0\\]\\.character: /dev/zero: the character file is a character device"
         -- ${CLI} simulate --scene ${DATA}/character_device_scene.json)
cli_test(simulate_scene_is_a_fifo 2 "scene\\.fifo: the scene file is a FIFO" -- sh -c
         "mkdir -p ${SCRATCH} && rm -f ${SCRATCH}/scene.fifo && mkfifo ${SCRATCH}/scene.fifo && exec $<TARGET_FILE:crowdsynth> simulate --scene ${SCRATCH}/scene.fifo")
cli_test(render_state_is_a_fifo 2 "state\\.fifo: the state file is a FIFO" -- sh -c
         "mkdir -p ${SCRATCH} && rm -f ${SCRATCH}/state.fifo && mkfifo ${SCRATCH}/state.fifo && exec $<TARGET_FILE:crowdsynth> render --state ${SCRATCH}/state.fifo --out ${SCRATCH}/state_fifo")
cli_test(render_resume_manifest_fifo 2 "cannot resume: .*resume_fifo/render\\.json: the render manifest is a FIFO" -- sh -c
         "rm -rf ${SCRATCH}/resume_fifo && mkdir -p ${SCRATCH}/resume_fifo && mkfifo ${SCRATCH}/resume_fifo/render.json && exec $<TARGET_FILE:crowdsynth> render --bvh ${DATA}/synthetic_walk.bvh --frames 2 --width 32 --height 32 --out ${SCRATCH}/resume_fifo --resume")
# A closed stderr (its reader exited) does not kill a render: SIGPIPE is ignored, the frames complete.
cli_test(render_stderr_closed 0 "render exit 0, 3 frames" -- bash -c
         "rm -rf ${SCRATCH}/stderr_closed && $<TARGET_FILE:crowdsynth> render --bvh ${DATA}/synthetic_walk.bvh --frames 3 --out ${SCRATCH}/stderr_closed 2>&1 | head -n 1 >/dev/null$<SEMICOLON> echo render exit \${PIPESTATUS[0]}, $(ls ${SCRATCH}/stderr_closed/frame_*.png | wc -l) frames")
# Empty paths and empty list entries are refused at the flag (--out '' ended in a raw filesystem
# error, --video '' was ignored, --styles ',,,' meant every style).
cli_test(render_out_empty 2 "--out: must not be empty" -- bash -c "$<TARGET_FILE:crowdsynth> render --out '' --frames 1")
cli_test(render_video_empty 2 "--video: must not be empty" -- bash -c "$<TARGET_FILE:crowdsynth> render --video '' --frames 1")
cli_test(render_styles_empty_entry 2 "--styles: has an empty entry: ',,,'" -- ${CLI} render --styles ,,, --frames 1
         --out ${SCRATCH}/styles_empty)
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
cli_test(export_bvh_unwritable 1 "--out: cannot write /proc/" -- ${CLI} export-bvh --out /proc/crowdsynth_walk.bvh)
# A full disk and a read-only mount (tests/app/small_disk.sh, a tmpfs in a private mount
# namespace): exit 1 with the system's reason, as the README's exit-code table says for a full or
# unwritable disk (export-bvh and export-gltf exited 2; simulate gave no reason), nothing left.
set(SMALL_DISK ${CMAKE_CURRENT_SOURCE_DIR}/small_disk.sh)
add_test(NAME cli/export_bvh_full_disk COMMAND ${SMALL_DISK} full 1 "--out: cannot write .*walk\\.bvh.*No space left on device"
         walk.bvh -- ${CLI} export-bvh --seconds 4)
add_test(NAME cli/export_gltf_full_disk COMMAND ${SMALL_DISK} full 1 "--out: cannot write .*walk\\.glb.*No space left on device"
         walk.glb -- ${CLI} export-gltf --seconds 2)
add_test(NAME cli/simulate_read_only COMMAND ${SMALL_DISK} ro 1 "--out: cannot write .*state\\.bin: .*: Read-only file system"
         state.bin -- ${CLI} simulate --seconds 0.2)
set_tests_properties(cli/export_bvh_full_disk cli/export_gltf_full_disk cli/simulate_read_only PROPERTIES
                     ENVIRONMENT "${LVP}" SKIP_RETURN_CODE 77)
add_test(NAME cli/export_bvh_bad_left_nothing COMMAND sh -c "! test -e ${SCRATCH}/bad.bvh")
set_tests_properties(cli/export_bvh_bad_left_nothing PROPERTIES DEPENDS
  "cli/export_bvh_unknown_style;cli/export_bvh_blend_unknown_style;cli/export_bvh_blend_syntax;cli/export_bvh_blend_negative;cli/export_bvh_blend_zero;cli/export_bvh_blend_twice;cli/export_bvh_style_and_blend;cli/export_bvh_seconds_zero;cli/export_bvh_seconds_negative;cli/export_bvh_bad_drive")

# export-gltf: scene characters and a synthesized walk as animated skinned glTF (the round trip,
# structure and FK twin are tests/io/gltf_animation_test); bad flags exit 2 and write nothing.
set(GLTF_SCENE ${SCENES}/folk-dance.json)
foreach(run a b)
  cli_test(export_gltf_scene_${run} 0
           "wrote .*crowd_${run}\\.glb \\(3 characters, 61 keyframes at 30 fps over 2 s, scene folk-dance\\)" -- ${CLI}
           export-gltf --scene ${GLTF_SCENE} --characters 0,5,12 --seconds 2 --out ${SCRATCH}/crowd_${run}.glb)
endforeach()
# A GLB: magic "glTF", version 2, total length field = file size; the same scene twice, same bytes.
add_test(NAME cli/export_gltf_scene_file COMMAND sh -c
         "f=${SCRATCH}/crowd_a.glb; test \"$(head -c 4 $f)\" = glTF && test $(od -An -tu4 -j4 -N4 $f) -eq 2 && test $(od -An -tu4 -j8 -N4 $f) -eq $(stat -c %s $f) && cmp $f ${SCRATCH}/crowd_b.glb && ! test -e $f.tmp")
set_tests_properties(cli/export_gltf_scene_file PROPERTIES DEPENDS "cli/export_gltf_scene_a;cli/export_gltf_scene_b")
cli_test(export_gltf_text 0 "wrote .*crowd\\.gltf \\(1 character, 13 keyframes at 24 fps over 0\\.5 s, scene folk-dance\\)"
         -- ${CLI} export-gltf --scene ${GLTF_SCENE} --characters 7 --seconds 0.5 --fps 24 --out ${SCRATCH}/crowd.gltf)
add_test(NAME cli/export_gltf_text_file COMMAND sh -c
         "grep -q '\"animations\"' ${SCRATCH}/crowd.gltf && grep -q 'data:application/octet-stream;base64,' ${SCRATCH}/crowd.gltf && grep -q '\"c7_pelvis\"' ${SCRATCH}/crowd.gltf")
set_tests_properties(cli/export_gltf_text_file PROPERTIES DEPENDS cli/export_gltf_text)
cli_test(export_gltf_default_scene 0 "wrote .*default_scene\\.glb \\(2 characters, 4 keyframes at 10 fps over 0\\.3 s, scene default\\)"
         -- ${CLI} export-gltf --characters 3,140 --seconds 0.3 --fps 10 --out ${SCRATCH}/default_scene.glb)
cli_test(export_gltf_walk 0 "wrote .*walk\\.glb \\(1 character, 25 keyframes at 24 fps over 1 s, style angry, oscillator drive\\)"
         -- ${CLI} export-gltf --style angry --seconds 1 --fps 24 --out ${SCRATCH}/walk.glb)
cli_test(export_gltf_walk_blend 0 "blend straight=0.5,rushed=1.5, phase drive" -- ${CLI} export-gltf
         --blend straight=0.5,rushed=1.5 --drive phase --seconds 0.5 --out ${SCRATCH}/walk_blend.gltf)
# Uniform sizes (height_scale, height_jitter) are exported as the root joint's scale: character 1
# of tests/data/sizes_scene.json is sized, character 5 is not (exactly one node scale in the file;
# the values against the CPU animation are tests/io/gltf_animation_test).
cli_test(export_gltf_sizes 0 "wrote .*sizes\\.gltf \\(2 characters, 31 keyframes at 30 fps over 1 s, scene sizes\\)" --
         ${CLI} export-gltf --scene ${DATA}/sizes_scene.json --characters 1,5 --seconds 1 --out ${SCRATCH}/sizes.gltf)
add_test(NAME cli/export_gltf_sizes_file COMMAND sh -c "test $(grep -o '\"scale\"' ${SCRATCH}/sizes.gltf | wc -l) -eq 1")
set_tests_properties(cli/export_gltf_sizes_file PROPERTIES DEPENDS cli/export_gltf_sizes)
# The exports re-read with tinygltf by a small program (check_gltf_export.cpp): per character a
# skin with the model skeleton's joints (names, order, parents), the root translation and joint
# rotation channels, and the keyframe count and duration the command reported.
add_executable(check_gltf_export check_gltf_export.cpp)
target_link_libraries(check_gltf_export PRIVATE crowdsynth_core crowdsynth_warnings)
set(GLTF_MODEL ${PROJECT_SOURCE_DIR}/assets/default_model.csm)
foreach(check "scene_a;crowd_a.glb;3;61;2" "text;crowd.gltf;1;13;0.5" "default_scene;default_scene.glb;2;4;0.3"
              "walk;walk.glb;1;25;1" "sizes;sizes.gltf;2;31;1")
  list(GET check 0 run)
  list(GET check 1 file)
  list(SUBLIST check 2 3 expected)
  add_test(NAME cli/export_gltf_${run}_reimport COMMAND check_gltf_export ${SCRATCH}/${file} ${GLTF_MODEL} ${expected})
  set_tests_properties(cli/export_gltf_${run}_reimport PROPERTIES DEPENDS cli/export_gltf_${run})
endforeach()
# The Khronos glTF-Validator on the exports: no errors, no warnings (skipped, exit 77, when node or
# the npm package gltf-validator is not installed; see gltf_validate.sh).
add_test(NAME cli/export_gltf_khronos_validator COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validate.sh
         ${SCRATCH}/crowd_a.glb ${SCRATCH}/crowd.gltf ${SCRATCH}/default_scene.glb ${SCRATCH}/walk.glb
         ${SCRATCH}/walk_blend.gltf)
set_tests_properties(cli/export_gltf_khronos_validator PROPERTIES SKIP_RETURN_CODE 77 DEPENDS
  "cli/export_gltf_scene_a;cli/export_gltf_text;cli/export_gltf_default_scene;cli/export_gltf_walk;cli/export_gltf_walk_blend")
# Blender's own importers (blender_import.sh, blender -b): a 3-character glTF of folk-dance as 3
# armatures of 24 bones, each with its own action, and a BVH walk, bone positions equal to the
# files' joints. Skipped (exit 77) where blender is not on PATH (tools/setup leaves it out).
add_test(NAME cli/export_blender_import COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blender_import.sh ${CLI} ${GLTF_SCENE}
         0,5,12 ${SCRATCH}/blender_import)
set_tests_properties(cli/export_blender_import PROPERTIES ENVIRONMENT "${LVP}" SKIP_RETURN_CODE 77 TIMEOUT 120)
# docs/scene.schema.json against the scene parser (scene_schema.sh): every shipped and test scene
# valid (ajv, draft 2020-12) and accepted, every bad scene input refused by both but those whose
# rule JSON Schema cannot state (listed there with the reason). The parser's verdict comes from
# scene_verdict (load_scene and the placement, no characters, no Vulkan). Skipped (exit 77) when
# node or ajv-cli (tools/setup, .npm-tools/) is not installed.
add_executable(scene_verdict scene_verdict.cpp)
target_link_libraries(scene_verdict PRIVATE crowdsynth_core crowdsynth_warnings)
add_test(NAME schema/scene_schema COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scene_schema.sh $<TARGET_FILE:scene_verdict>
         ${PROJECT_SOURCE_DIR}/assets/default_model.csm)
set_tests_properties(schema/scene_schema PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
set(GLTF_BAD ${SCRATCH}/bad_export.glb)
cli_test(export_gltf_unknown_character 2
         "--characters: character 20 is not in the scene \\(.*folk-dance\\.json has 20 characters, 0 \\.\\. 19\\)"
         -- ${CLI} export-gltf --scene ${GLTF_SCENE} --characters 0,20 --out ${GLTF_BAD})
cli_test(export_gltf_character_syntax 2 "--characters: 'x' is not a character index" -- ${CLI} export-gltf
         --scene ${GLTF_SCENE} --characters 1,x --out ${GLTF_BAD})
cli_test(export_gltf_character_negative 2 "--characters: '-1' is not a character index" -- ${CLI} export-gltf
         --scene ${GLTF_SCENE} --characters=-1 --out ${GLTF_BAD})
cli_test(export_gltf_character_twice 2 "--characters: character 5 is given twice" -- ${CLI} export-gltf
         --scene ${GLTF_SCENE} --characters 5,1,5 --out ${GLTF_BAD})
cli_test(export_gltf_scene_without_characters 2 "--characters: required with --scene" -- ${CLI} export-gltf
         --scene ${GLTF_SCENE} --out ${GLTF_BAD})
cli_test(export_gltf_seconds_negative 2 "--seconds: must be a positive number of seconds, got -2" -- ${CLI}
         export-gltf --scene ${GLTF_SCENE} --characters 0 --seconds -2 --out ${GLTF_BAD})
cli_test(export_gltf_seconds_zero_walk 2 "--seconds: must be a positive number of seconds, got 0" -- ${CLI}
         export-gltf --seconds 0 --out ${GLTF_BAD})
cli_test(export_gltf_fps_above_step_rate 2 "--fps: at most the scene's step rate, 60 \\(its dt is 0\\.0166667 s\\)"
         -- ${CLI} export-gltf --scene ${GLTF_SCENE} --characters 0 --fps 120 --out ${GLTF_BAD})
cli_test(export_gltf_bad_extension 2 "--out: .*crowd\\.fbx: the extension must be \\.glb \\(binary\\) or \\.gltf \\(text\\)"
         -- ${CLI} export-gltf --scene ${GLTF_SCENE} --characters 0 --out ${SCRATCH}/crowd.fbx)
cli_test(export_gltf_bad_scene 2 "unknown_style\\.json: groups\\[0\\]\\.style: unknown style 'happy'" -- ${CLI}
         export-gltf --scene ${PROJECT_SOURCE_DIR}/tests/bad_inputs/scene/unknown_style.json --characters 0
         --out ${GLTF_BAD})
cli_test(export_gltf_missing_scene 2 "--scene: file does not exist" -- ${CLI} export-gltf
         --scene ${SCRATCH}/no_such_scene.json --characters 0 --out ${GLTF_BAD})
cli_test(export_gltf_style_with_scene 2 "excludes" -- ${CLI} export-gltf --scene ${GLTF_SCENE} --characters 0
         --style angry --out ${GLTF_BAD})
cli_test(export_gltf_unknown_style 2 "unknown style 'sad' \\(the model has: straight, " -- ${CLI} export-gltf
         --style sad --out ${GLTF_BAD})
cli_test(export_gltf_too_long 2 "more than 20,000,000 joint keyframes" -- ${CLI} export-gltf
         --characters 0,1,2,3,4,5,6,7,8,9 --seconds 36000 --fps 60 --out ${GLTF_BAD})
# The file holds the procedural humanoid at uniform sizes only: characters of a group wearing a
# glTF character, or with a width scale, are refused naming the character, its group and the field.
cli_test(export_gltf_refuses_character 2
         "^crowdsynth: error: --characters: character 0 is in group 0 'knights' of .*knights\\.json, which wears the character 'knight': export-gltf writes the procedural humanoid only \\(docs/export\\.md\\)$"
         -- ${CLI} export-gltf --scene ${SCENES}/knights.json --characters 0 --out ${GLTF_BAD})
cli_test(export_gltf_refuses_width 2
         "^crowdsynth: error: --characters: character 9 is in group 1 'walkers' of .*knights\\.json, which has width_jitter 0\\.1: export-gltf writes uniform sizes only"
         -- ${CLI} export-gltf --scene ${SCENES}/knights.json --characters 9,2 --out ${GLTF_BAD})
cli_test(export_gltf_missing_folder 2 "--out: cannot write .*/no_such_folder/x\\.glb: .* is not an existing folder"
         -- ${CLI} export-gltf --style angry --out ${SCRATCH}/no_such_folder/x.glb)
cli_test(export_gltf_unwritable 1 "--out: cannot write /proc/" -- ${CLI} export-gltf --out /proc/crowdsynth.glb)
add_test(NAME cli/export_gltf_bad_left_nothing COMMAND sh -c
         "! test -e ${GLTF_BAD} && ! test -e ${GLTF_BAD}.tmp && ! test -e ${SCRATCH}/crowd.fbx")
set_tests_properties(cli/export_gltf_bad_left_nothing PROPERTIES DEPENDS
  "cli/export_gltf_unknown_character;cli/export_gltf_character_syntax;cli/export_gltf_character_negative;cli/export_gltf_character_twice;cli/export_gltf_scene_without_characters;cli/export_gltf_seconds_negative;cli/export_gltf_seconds_zero_walk;cli/export_gltf_fps_above_step_rate;cli/export_gltf_bad_extension;cli/export_gltf_bad_scene;cli/export_gltf_missing_scene;cli/export_gltf_style_with_scene;cli/export_gltf_unknown_style;cli/export_gltf_too_long;cli/export_gltf_refuses_character;cli/export_gltf_refuses_width")

# learn --add-style: every bad input exits 2 and writes nothing; on the shared mocap (skipped when
# absent) a CMU-16 walk is added to the default model and rendered.
add_test(NAME cli/learn_add_style_bad COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/learn_add_style.sh ${CLI}
         ${PROJECT_SOURCE_DIR} ${SCRATCH}/add_style_bad)
add_test(NAME cli/learn_add_style_mocap COMMAND env ${LVP} ${CMAKE_CURRENT_SOURCE_DIR}/learn_add_style.sh ${CLI}
         ${PROJECT_SOURCE_DIR} ${SCRATCH}/add_style_mocap ${PROJECT_SOURCE_DIR}/../shared/mocap)
set_tests_properties(cli/learn_add_style_mocap PROPERTIES SKIP_RETURN_CODE 77)
# The learner end to end on a tiny synthetic clip, then export-bvh from the model it wrote.
cli_test(learn_smoke 0 "wrote .*learn_smoke\\.csm \\([0-9]+ bytes, 1 styles, 2 sources, 7 learned DOFs\\)" -- ${CLI}
         learn --config ${DATA}/learn_smoke.json --mocap ${DATA} --out ${SCRATCH}/learn_smoke.csm)
cli_test(learn_smoke_export 0 "wrote .*learn_smoke\\.bvh \\(10 frames at 20 fps, style legs, oscillator drive\\)" --
         ${CLI} export-bvh --model ${SCRATCH}/learn_smoke.csm --out ${SCRATCH}/learn_smoke.bvh --seconds 0.5 --fps 20)
set_tests_properties(cli/learn_smoke_export PROPERTIES DEPENDS cli/learn_smoke)

# Video output (--video): the stream ffprobe reads back (H.264 and VP9), and clear failures without ffmpeg or
# when it fails; each leaves nothing half-written. Bad combinations exit 2 before any work.
foreach(case stream webm no_ffmpeg ffmpeg_fails)
  add_test(NAME cli/render_video_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_video.sh ${case} ${CLI}
           ${SCRATCH} ${SCENES}/folk-dance.json)
  set_tests_properties(cli/render_video_${case} PROPERTIES ENVIRONMENT "${LVP}"
                       SKIP_RETURN_CODE 77)
endforeach()
# Frame-exact: the decoded video against the PNG sequence of the same render, frame by frame,
# and both runs' progress lines (render_video.sh frames).
add_executable(compare_video_frames compare_video_frames.cpp)
target_link_libraries(compare_video_frames PRIVATE crowdsynth_core crowdsynth_warnings)
add_test(NAME cli/render_video_frames COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_video.sh frames ${CLI} ${SCRATCH}
         ${SCENES}/folk-dance.json $<TARGET_FILE:compare_video_frames>)
set_tests_properties(cli/render_video_frames PROPERTIES ENVIRONMENT "${LVP}" SKIP_RETURN_CODE 77)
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
foreach(case sigint sigterm sigkill device-lost full-disk)
  add_test(NAME cli/render_interrupt_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_interrupt.sh ${case}
           ${CLI} ${SCRATCH} ${SCENES}/folk-dance.json)
  set_tests_properties(cli/render_interrupt_${case} PROPERTIES DEPENDS cli/render_interrupt_reference)
endforeach()
set_tests_properties(cli/render_interrupt_reference cli/render_interrupt_sigint cli/render_interrupt_sigterm
                     cli/render_interrupt_sigkill cli/render_interrupt_device-lost cli/render_interrupt_full-disk
                     PROPERTIES ENVIRONMENT "${LVP}")
set_tests_properties(cli/render_interrupt_full-disk PROPERTIES SKIP_RETURN_CODE 77)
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

# One CLI test a row of a bad-input corpus manifest (tests/bad_inputs/<corpus>/EXPECTED.txt:
# file<TAB>...<TAB>defect): cli/<prefix>_<stem> runs CHECKER CLI <folder>/<file> <the row's fields
# between the file and the defect> SCRATCH/<prefix>_<stem>, pinned to lavapipe with validation.
function(corpus_cli_tests corpus prefix checker)
  set(dir ${PROJECT_SOURCE_DIR}/tests/bad_inputs/${corpus})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${dir}/EXPECTED.txt)
  file(STRINGS ${dir}/EXPECTED.txt rows REGEX "^[^#]")
  foreach(row ${rows})
    string(REPLACE "\t" ";" fields "${row}")
    list(POP_FRONT fields file)
    list(POP_BACK fields)  # the defect, for the reader
    get_filename_component(stem ${file} NAME_WE)
    add_test(NAME cli/${prefix}_${stem} COMMAND ${checker} ${CLI} ${dir}/${file} ${fields} ${SCRATCH}/${prefix}_${stem})
    set_tests_properties(cli/${prefix}_${stem} PROPERTIES ENVIRONMENT "${LVP}")
  endforeach()
endfunction()
# Malformed model files (tests/bad_inputs/model, EXPECTED.txt: file, text, defect): each is one
# error line naming the file, exit 2, and no output folder.
corpus_cli_tests(model bad_model ${CMAKE_CURRENT_SOURCE_DIR}/expect_bad_model.sh)
# Smaller refusals of issue 18, item 12: an integer flag given a fraction says so, a seed outside
# 0 .. 2^64-1 is refused (both were taken as 2^64-1), a /proc file is read by reading (it was an
# "empty file"), a folder as a joint map or a character file is called a folder.
cli_test(render_width_fraction 2 "--width: value 320\\.5 is not an integer" -- ${CLI} render --width 320.5 --out ${SCRATCH}/w)
cli_test(render_count_overflow 2 "--count: value 99999999999999999999 not in range 1 to 1000000" -- ${CLI} render
         --count 99999999999999999999 --out ${SCRATCH}/w)
cli_test(render_seed_negative 2 "--seed: value -1 is not an unsigned integer" -- ${CLI} render --seed -1 --out ${SCRATCH}/w)
cli_test(render_seed_2_64 2 "--seed: value 18446744073709551616 not in range 0 to 18446744073709551615" -- ${CLI}
         render --seed 18446744073709551616 --out ${SCRATCH}/w)
cli_test(learn_seed_negative 2 "--seed: value -1 is not an unsigned integer" -- ${CLI} learn --seed -1
         --config ${DATA}/learn_smoke.json --out ${SCRATCH}/w.csm)
cli_test(render_bvh_proc_file 2 "/proc/self/status:1: expected HIERARCHY, got 'Name:'" -- ${CLI} render
         --bvh /proc/self/status --frames 1 --out ${SCRATCH}/w)
cli_test(learn_joint_map_folder 2 "learn_map_folder\\.json: styles\\[0\\]\\.clips\\[0\\]\\.map: .*joint_maps/: the joint map is a folder, not a regular file"
         -- ${CLI} learn --config ${DATA}/learn_map_folder.json --mocap ${DATA} --out ${SCRATCH}/w.csm)
add_test(NAME cli/render_character_folder COMMAND sh -c "mkdir -p ${SCRATCH}/char_folder.json && sed 's|\\.\\./bad_inputs/character/topology_mismatch\\.json|${SCRATCH}/char_folder.json|' ${DATA}/bad_character_scene.json > ${SCRATCH}/char_folder_scene.json && ${EXPECT} 2 'groups\\[0\\]\\.character: .*char_folder\\.json: the character file is a folder, not a regular file' -- ${CLI} render --scene ${SCRATCH}/char_folder_scene.json --frames 1 --out ${SCRATCH}/char_folder_out")
set_tests_properties(cli/render_character_folder PROPERTIES ENVIRONMENT "${LVP}")
# Every path that builds a crowd refuses one over the device's limits before building it, naming
# the flag that set the count (issue 18; render's paths have their own tests): bench's CPU and GPU
# pipelines (--counts), simulate --out and --animation gpu, view (under Xvfb), and the CPU
# simulation's placement limit of a rescaled scene.
set(STADIUM ${PROJECT_SOURCE_DIR}/assets/scenes/stadium.json)
cli_test(bench_cpu_counts_too_many 2 "--counts 200000: at most [0-9]+ characters fit this device's [0-9]+ MiB storage-buffer range"
         -- ${CLI} bench --pipeline cpu --counts 200000 --frames 5)
cli_test(bench_gpu_counts_too_many 2 "--counts 200000: 200000 characters, at most [0-9]+ fit this device" -- ${CLI}
         bench --counts 1000,200000 --frames 5 --no-ceilings)
cli_test(render_cpu_scene_count_too_many 2 "--count 200000: at most [0-9]+ characters fit this device's [0-9]+ MiB storage-buffer range"
         -- ${CLI} render --scene ${STADIUM} --count 200000 --animation cpu --frames 1 --out ${SCRATCH}/cpu_scene_too_many)
cli_test(simulate_out_count_too_many 2 "--count 200000: 200000 characters, at most [0-9]+ fit this device" -- ${CLI}
         simulate --scene ${STADIUM} --count 200000 --out ${SCRATCH}/too_many.bin --seconds 0.1)
cli_test(simulate_gpu_count_too_many 2 "--count 200000: 200000 characters, at most [0-9]+ fit this device" -- ${CLI}
         simulate --scene ${STADIUM} --count 200000 --animation gpu --seconds 0.1)
# A grown scene keeps its placements' spacing: the following scene's chain of 8 on a 10.5 m line,
# grown to about 1,000, used to start on top of itself (8,254 collision events in 20 s).
cli_test(simulate_count_keeps_spacing 0 "collisions: 0 events" -- ${CLI}
         simulate --scene ${PROJECT_SOURCE_DIR}/assets/scenes/following.json --count 2000 --seconds 2)
add_test(NAME cli/view_count_too_many COMMAND sh -c "command -v xvfb-run >/dev/null || exit 77; xvfb-run -a ${EXPECT} 2 '--count 200000: 200000 characters, at most [0-9]+ fit this device' -- ${CLI} view --scene ${STADIUM} --count 200000 --frames 1")
set_tests_properties(cli/view_count_too_many PROPERTIES ENVIRONMENT "${LVP}" SKIP_RETURN_CODE 77 RESOURCE_LOCK xvfb)
# The README's exit codes (0 success, 1 runtime failure: no Vulkan device, an unwritable or full
# disk; 2 bad input), one test per code and command (issue 18). 130/143 are render's interrupt
# tests (cli/render_interrupt_*); view's 0 is cli/view_xvfb_*, its 1 cli/view_no_display.
set(NO_VK VK_DRIVER_FILES=${SCRATCH}/no_such_icd.json)
set(NO_VK_TEXT "no Vulkan driver found")
cli_test(exit_info_0 0 "Vulkan devices \\([0-9]+\\)" -- ${CLI} info)
cli_test(exit_info_1 1 "${NO_VK_TEXT}" ${NO_VK} -- ${CLI} info)
cli_test(exit_info_2 2 "--bogus" -- ${CLI} info --bogus)
cli_test(exit_render_0 0 "wrote 1 frames" -- ${CLI} render --frames 1 --width 32 --height 32 --out ${SCRATCH}/exit_render)
cli_test(exit_render_1 1 "${NO_VK_TEXT}" ${NO_VK} -- ${CLI} render --frames 1 --out ${SCRATCH}/exit_render_1)
cli_test(exit_render_2 2 "--frames" -- ${CLI} render --frames 0 --out ${SCRATCH}/exit_render_2)
cli_test(exit_view_2 2 "--width: value 1\\.5 is not an integer" DISPLAY= -- ${CLI} view --width 1.5)
cli_test(exit_bench_0 0 "\\| 10 \\|" -- ${CLI} bench --pipeline cpu --counts 10 --frames 3 --warmup 1 --width 32 --height 32
         --out ${SCRATCH}/exit_bench)
cli_test(exit_bench_1 1 "${NO_VK_TEXT}" ${NO_VK} -- ${CLI} bench --pipeline cpu --counts 10 --frames 3 --warmup 1)
cli_test(exit_bench_2 2 "--counts: value 0 not in range" -- ${CLI} bench --counts 0)
cli_test(exit_simulate_0 0 "simulated" -- ${CLI} simulate --seconds 0.2)
cli_test(exit_simulate_1 1 "${NO_VK_TEXT}" ${NO_VK} -- ${CLI} simulate --seconds 0.2 --out ${SCRATCH}/exit_simulate.bin)
cli_test(exit_simulate_2 2 "--seconds" -- ${CLI} simulate --seconds -1)
cli_test(exit_export_bvh_0 0 "wrote .*exit\\.bvh" -- ${CLI} export-bvh --seconds 0.5 --out ${SCRATCH}/exit.bvh)
cli_test(exit_export_bvh_1 1 "--out: cannot write /proc/" -- ${CLI} export-bvh --out /proc/exit.bvh)
cli_test(exit_export_bvh_2 2 "--fps" -- ${CLI} export-bvh --fps 0 --out ${SCRATCH}/exit_2.bvh)
cli_test(exit_export_gltf_0 0 "wrote .*exit\\.glb" -- ${CLI} export-gltf --seconds 0.5 --out ${SCRATCH}/exit.glb)
cli_test(exit_export_gltf_1 1 "--out: cannot write /proc/" -- ${CLI} export-gltf --out /proc/exit.glb)
cli_test(exit_export_gltf_2 2 "--fps" -- ${CLI} export-gltf --fps 0 --out ${SCRATCH}/exit_2.glb)
cli_test(exit_learn_1 1 "--out: cannot write to /proc: /proc: No such file or directory" -- ${CLI} learn --config ${DATA}/learn_smoke.json
         --mocap ${DATA} --out /proc/exit.csm)
cli_test(exit_learn_2 2 "learn_map_folder\\.json" -- ${CLI} learn --config ${DATA}/learn_map_folder.json --mocap ${DATA}
         --out ${SCRATCH}/exit_learn.csm)
# Stale temporaries (item 12): a run killed while writing its manifest left render.json.tmp,
# which --resume now removes; a SIGKILLed --video left OUT.mp4.tmp, which the next run removes.
add_test(NAME cli/render_resume_stale_manifest_tmp COMMAND sh -c "rm -rf ${SCRATCH}/stale && ${CLI} render --frames 2 --width 32 --height 32 --out ${SCRATCH}/stale >/dev/null 2>&1 && echo half > ${SCRATCH}/stale/render.json.tmp && ${CLI} render --frames 3 --width 32 --height 32 --resume --out ${SCRATCH}/stale 2>&1 | grep -q 'removed the stale .*render\\.json\\.tmp' && test ! -e ${SCRATCH}/stale/render.json.tmp && test -e ${SCRATCH}/stale/frame_00002.png")
add_test(NAME cli/render_video_stale_tmp COMMAND sh -c "rm -rf ${SCRATCH}/stale_video && mkdir -p ${SCRATCH}/stale_video && echo half > ${SCRATCH}/stale_video/v.mp4.tmp && ${CLI} render --frames 2 --width 32 --height 32 --video ${SCRATCH}/stale_video/v.mp4 >/dev/null 2>&1 && test -s ${SCRATCH}/stale_video/v.mp4 && test ! -e ${SCRATCH}/stale_video/v.mp4.tmp")
set_tests_properties(cli/render_resume_stale_manifest_tmp cli/render_video_stale_tmp PROPERTIES ENVIRONMENT "${LVP}")
# A BVH whose left hand End Site points back up along the forearm parses, but no body can be
# built for it: the refusal names the BVH and the joint (it was exit 1, "skinned mesh: vertex 1180
# has a non-finite attribute", naming nothing; issue 18, item 6).
cli_test(render_bvh_hand_folds_back 2 "hand_folds_back\\.bvh: humanoid mesh: the arm at joint 'lhand' folds back onto itself" --
         ${CLI} render --bvh ${DATA}/hand_folds_back.bvh --frames 1 --width 64 --height 64 --out ${SCRATCH}/hand_folds_back)
# The same refusals on the other commands that read a model (issue 18, items 7, 8, 11): a joint
# with children flagged End Site (export-bvh ended exit 1 naming no file), a dt of 1e-9 s (a 0.3 s
# export took 28 s), a damaged LUT byte of a version-2 file (version 1 took such flips silently).
set(BAD_MODELS ${PROJECT_SOURCE_DIR}/tests/bad_inputs/model)
cli_test(export_bvh_end_site_parent 2 "joint_end_site_with_child\\.csm: skeleton: .*'femur' is an End Site but has children" -- ${CLI}
         export-bvh --model ${BAD_MODELS}/joint_end_site_with_child.csm --out ${SCRATCH}/end_site.bvh)
cli_test(export_gltf_end_site_parent 2 "joint_end_site_with_child\\.csm: skeleton: .*End Site" -- ${CLI}
         export-gltf --model ${BAD_MODELS}/joint_end_site_with_child.csm --out ${SCRATCH}/end_site.glb)
cli_test(simulate_end_site_parent 2 "joint_end_site_with_child\\.csm: skeleton: .*End Site" -- ${CLI}
         simulate --model ${BAD_MODELS}/joint_end_site_with_child.csm --out ${SCRATCH}/end_site.bin)
cli_test(export_bvh_dt_tiny 2 "oscillator_dt_tiny\\.csm: oscillator dt 1e-09 s is outside \\[0\\.0001, 0\\.1\\)" -- ${CLI}
         export-bvh --model ${BAD_MODELS}/oscillator_dt_tiny.csm --seconds 0.3 --out ${SCRATCH}/dt_tiny.bvh)
cli_test(export_bvh_damaged_lut 2 "v2_lut_value_flipped\\.csm: section 5 \\(LUTS\\): checksum mismatch" -- ${CLI}
         export-bvh --model ${BAD_MODELS}/v2_lut_value_flipped.csm --out ${SCRATCH}/lut.bvh)
# The interactive viewer (docs/viewer.md). Without a display it fails cleanly; bad input exits 2
# before any window opens (DISPLAY empty shows that no window was needed for the check). Under
# Xvfb (tests/app/view_xvfb.sh): frame 0 matches `render` of the same scene, camera and size,
# with the text line in its band; a scripted run sends a group, changes its style, pauses and
# steps, checked in the state file; a scripted drag, zoom and window resize (swapchain recreation);
# a display without a Vulkan driver fails with one line.
# Validation (incl. synchronization) is on in all of them.
cli_test(view_help 0 "--screenshot" -- ${CLI} view --help)
cli_test(view_no_display 1 "cannot open a window: .*display" DISPLAY= -- ${CLI} view --frames 1)
cli_test(view_bad_scene 2 "truncated\\.json:1:[0-9]+: invalid JSON" DISPLAY= -- ${CLI} view --frames 1
         --scene ${PROJECT_SOURCE_DIR}/tests/bad_inputs/scene/truncated.json)
cli_test(view_screenshot_no_folder 2 "--screenshot: cannot write .*no_such_folder/v\\.png: .* is not an existing folder"
         DISPLAY= -- ${CLI} view --frames 1 --screenshot ${SCRATCH}/no_such_folder/v.png)
# Malformed scripts (tests/bad_inputs/view_script, EXPECTED.txt: file, line, text, defect): each
# is one error line naming the file and line, exit 2 with DISPLAY empty (checked before any
# window), and neither --screenshot nor --state-out is created.
corpus_cli_tests(view_script view_bad_script ${CMAKE_CURRENT_SOURCE_DIR}/expect_bad_view_script.sh)
cli_test(view_missing_script 2 "no_such_script\\.txt: the script does not exist" DISPLAY= --
         ${CLI} view --frames 1 --script ${SCRATCH}/no_such_script.txt)
add_executable(compare_view_screenshot compare_view_screenshot.cpp)
target_link_libraries(compare_view_screenshot PRIVATE crowdsynth_core crowdsynth_warnings)
foreach(case compare script resize no_device)
  add_test(NAME cli/view_xvfb_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_xvfb.sh ${case} ${CLI}
           $<TARGET_FILE:compare_view_screenshot> ${SCRATCH})
  # One at a time: each keeps lavapipe busy on every core (Xvfb -displayfd picks free displays).
  set_tests_properties(cli/view_xvfb_${case} PROPERTIES ENVIRONMENT "${LVP}" SKIP_RETURN_CODE 77
                       RESOURCE_LOCK xvfb TIMEOUT 600)
endforeach()
# Render farm (docs/farm.md): the frame-range mapping partitions every sequence; the Slurm and
# Kubernetes job files parse; a recorded scene (follow camera) renders byte-identical frames in
# one run, as 4 parallel ranges through tools/farm/render-share and as a plain render --scene.
set(FARM ${PROJECT_SOURCE_DIR}/tools/farm)
add_test(NAME cli/farm_frame_range COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm_frame_range.sh ${FARM}/frame-range)
add_test(NAME cli/farm_job_syntax COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm_job_syntax.sh ${FARM})
set_tests_properties(cli/farm_job_syntax PROPERTIES SKIP_RETURN_CODE 77)
# The Indexed Job against the Kubernetes API's batch/v1 Job schema, offline (k8s_job_schema.sh:
# npm kubernetes-models, tools/setup; skipped, exit 77, where it is not installed).
add_test(NAME cli/farm_job_schema COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/k8s_job_schema.sh ${FARM}/render-indexed-job.yaml)
set_tests_properties(cli/farm_job_schema PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli/farm_ranges COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm_ranges.sh ${CLI} ${DATA}/farm_follow.json
         ${SCRATCH}/farm 8)
set_tests_properties(cli/farm_ranges PROPERTIES ENVIRONMENT "${LVP}")
# The Slurm job array on a real single-node cluster started by the test (farm_slurm.sh: munged,
# slurmctld, slurmd in a temporary folder, free ports): 4 tasks of tools/farm/render-array.sbatch,
# frames byte-identical to render --scene. Skipped (exit 77) where it cannot start the daemons:
# not root, or slurm-wlm and munge (tools/setup) not installed.
add_test(NAME cli/farm_slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm_slurm.sh ${CLI} ${DATA}/farm_follow.json
         ${SCRATCH}/farm_slurm 8)
set_tests_properties(cli/farm_slurm PROPERTIES ENVIRONMENT "${LVP}" SKIP_RETURN_CODE 77 TIMEOUT 240)
# Bad farm input: one line, exit 2, nothing written (the state file is the one farm_ranges records).
set(FARM_STATE ${SCRATCH}/farm/state.bin)
cli_test(farm_frames_reversed 2 "--frames 5:3: the range A:B renders frames A \\.\\. B-1 and needs A < B" -- ${CLI}
         render --frames 5:3 --out ${SCRATCH}/farm_bad)
cli_test(farm_frames_syntax 2 "--frames: expected N or A:B .*got '2:x'" -- ${CLI} render --frames 2:x
         --out ${SCRATCH}/farm_bad)
cli_test(farm_frames_zero 2 "--frames: 0 is not in \\[1, 10000000\\]" -- ${CLI} render --frames 0 --out ${SCRATCH}/farm_bad)
cli_test(farm_state_past_end 2 "--frames 6:12: .*state\\.bin has 8 frames \\(0 \\.\\. 7\\)" -- ${CLI} render
         --state ${FARM_STATE} --frames 6:12 --out ${SCRATCH}/farm_bad)
cli_test(farm_state_other_model 2 "state\\.bin: was recorded with another model than .*model_v1\\.csm" -- ${CLI} render
         --state ${FARM_STATE} --model ${DATA}/model_v1.csm --out ${SCRATCH}/farm_bad)
cli_test(farm_state_and_scene 2 "--state cannot be combined with --scene" -- ${CLI} render --state ${FARM_STATE}
         --scene ${DATA}/farm_follow.json --out ${SCRATCH}/farm_bad)
cli_test(farm_state_fps 2 "--fps 24: .*recorded at 30 fps" -- ${CLI} render --state ${FARM_STATE} --fps 24
         --out ${SCRATCH}/farm_bad)
cli_test(farm_state_truncated 2 "truncated_frame\\.csst: size [0-9]+ bytes, expected [0-9]+ .*\\(truncated\\)" -- ${CLI}
         render --state ${PROJECT_SOURCE_DIR}/tests/bad_inputs/state/truncated_frame.csst --out ${SCRATCH}/farm_bad)
cli_test(farm_state_bad_body 2 "v2_body_type_out_of_range\\.csst: bodies: character 1: type 2 is not a body type" -- ${CLI}
         render --state ${PROJECT_SOURCE_DIR}/tests/bad_inputs/state/v2_body_type_out_of_range.csst --out ${SCRATCH}/farm_bad)
cli_test(farm_record_cpu 2 "--out records the GPU animation" -- ${CLI} simulate --scene ${DATA}/farm_follow.json
         --animation cpu --out ${SCRATCH}/farm_bad.bin)
cli_test(farm_record_no_folder 2 "--out: cannot write .*no_such_folder/s\\.bin" -- ${CLI} simulate
         --scene ${DATA}/farm_follow.json --out ${SCRATCH}/no_such_folder/s.bin)
cli_test(farm_record_bad_scene 2 "camera_follow_character_out_of_range\\.json: camera\\.follow\\.character: must be in" -- ${CLI}
         simulate --scene ${PROJECT_SOURCE_DIR}/tests/bad_inputs/scene/camera_follow_character_out_of_range.json
         --out ${SCRATCH}/farm_bad.bin)
cli_test(farm_simulate_fps_without_out 2 "--fps needs --out" -- ${CLI} simulate --scene ${DATA}/farm_follow.json --fps 24)
set_tests_properties(cli/farm_state_past_end cli/farm_state_other_model cli/farm_state_and_scene cli/farm_state_fps
                     PROPERTIES DEPENDS cli/farm_ranges)
add_test(NAME cli/farm_bad_left_nothing COMMAND sh -c "! test -e ${SCRATCH}/farm_bad && ! test -e ${SCRATCH}/farm_bad.bin && ! test -e ${SCRATCH}/farm_bad.bin.tmp")
set_tests_properties(cli/farm_bad_left_nothing PROPERTIES DEPENDS
  "cli/farm_frames_reversed;cli/farm_frames_syntax;cli/farm_frames_zero;cli/farm_state_past_end;cli/farm_state_other_model;cli/farm_state_and_scene;cli/farm_state_fps;cli/farm_state_truncated;cli/farm_state_bad_body;cli/farm_record_cpu;cli/farm_record_no_folder;cli/farm_record_bad_scene")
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

# Recorded bodies (state format version 2 and later, docs/farm.md): scenes with sizes (humanoids with height
# and width jitter, no ../shared needed) and with the Knight (skipped without ../shared) record,
# and render from the recording (one run, 4 parallel ranges) byte-identical to render --scene; a
# small valid character (tiny_legs.gltf) renders from its recording, and a changed or missing
# character file is refused with one line.
add_test(NAME cli/farm_bodies_sizes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm_bodies.sh ${CLI} ${DATA}/farm_sizes.json
         ${SCRATCH}/farm_sizes 8)
add_test(NAME cli/farm_bodies_knights COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm_bodies.sh ${CLI} ${DATA}/farm_knights.json
         ${SCRATCH}/farm_knights 8 ${PROJECT_SOURCE_DIR}/../shared/mocap/kaykit-adventurers/Knight.glb)
add_test(NAME cli/farm_character_changed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm_character_changed.sh ${CLI}
         ${SCRATCH}/farm_character_changed ${PROJECT_SOURCE_DIR}/tests/bad_inputs/character/tiny_legs.gltf)
set_tests_properties(cli/farm_bodies_sizes cli/farm_bodies_knights cli/farm_character_changed PROPERTIES
                     ENVIRONMENT "${LVP}" SKIP_RETURN_CODE 77)

# bench --ceilings: the device's ceilings alone (tiny resolution, runs sized to 1 ms); the GPU
# bench ends with the pass / ceiling table (its row matched); bad ceiling flags exit 2. No assertion
# on any time.
cli_test(bench_help_ceilings 0 "--no-ceilings" -- ${CLI} bench --help)
cli_test(bench_ceilings 0 "^\\| RK4 \\+ LUT compute \\| [0-9]+ characters" -- ${CLI} bench --ceilings
         --width 64 --height 48 --ceiling-ms 1)
cli_test(bench_pass_ceilings 0 "^\\| 50 \\| vertex \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+x \\|"
         -- ${CLI} bench --counts 50 --skinning vertex --frames 3 --warmup 1 --cpu-steps 1 --width 64 --height 48
         --ceiling-ms 1 --out ${SCRATCH}/bench_pass_ceilings)
cli_test(bench_bad_ceiling_ms 2 "--ceiling-ms" -- ${CLI} bench --ceilings --ceiling-ms 0)
cli_test(bench_ceilings_and_counts 2 "--ceilings.*excludes.*--counts|--counts.*excludes.*--ceilings" -- ${CLI} bench
         --ceilings --counts 10)
cli_test(bench_ceilings_and_no_ceilings 2 "excludes" -- ${CLI} bench --ceilings --no-ceilings)
cli_test(bench_ceilings_cpu_pipeline 2 "--ceilings measures the device alone" -- ${CLI} bench --ceilings --pipeline cpu)


# Command-line habits: usage lines name the program, an unknown option before the subcommand is
# named, CLI11's messages read in the project's lower case, --quiet (before or after the
# subcommand) prints nothing but an error.
cli_test(usage_names_crowdsynth 0 "Usage: crowdsynth render \\[OPTIONS\\]" -- ${CLI} render --help)
cli_test(unknown_top_option 2 "error: unknown option --frobnicate \\(the options before a subcommand" -- ${CLI} --frobnicate)
cli_test(unknown_option_after_quiet 2 "error: unknown option --frob " -- ${CLI} -q --frob=1 render)
cli_test(parse_error_case 2 "error: the following argument was not expected: --bogus" -- ${CLI} render --bogus)
cli_test(no_subcommand_case 2 "error: a subcommand is required" -- ${CLI})
cli_test(quiet_error_still_shown 2 "error: --bvh: file does not exist" -- ${CLI} -q render --bvh ${SCRATCH}/none.bvh)
add_test(NAME cli/quiet_prints_nothing COMMAND sh -c
         "rm -rf \"$1\" && out=$(\"$0\" render --quiet --width 64 --height 36 --frames 2 --out \"$1\" 2>&1) && [ -z \"$out\" ] && [ -f \"$1/frame_00001.png\" ] || { echo \"output: $out\"; exit 1; }"
         ${CLI} ${SCRATCH}/quiet)
set_tests_properties(cli/quiet_prints_nothing PROPERTIES ENVIRONMENT "${LVP}")

# Outputs never replace a symbolic link, a FIFO or a device, and "-" is not a file name.
add_test(NAME cli/special_outputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/special_outputs.sh ${CLI} ${SCRATCH})
set_tests_properties(cli/special_outputs PROPERTIES ENVIRONMENT "${LVP}")

# Last: the sanitizer options for every test of this folder (tests/CMakeLists.txt).
crowdsynth_sanitizer_env()
