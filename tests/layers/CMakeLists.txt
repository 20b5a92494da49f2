# The layers of cmake/layers.cmake, proved: for every layer, a one-line file that includes a
# header of its own layer and one of a layer below compiles with that layer's flags, and one
# that includes a header of a layer above (or beside) it fails with "No such file" for exactly
# that header. Each probe is an object library outside `all`, built by the test itself
# (check_probe.cmake), so a layer that could see too much fails its test.
set(CROWDSYNTH_PROBE_DIR ${CMAKE_CURRENT_BINARY_DIR}/probes)

# crowdsynth_layer_probe(<layer target> <allowed|forbidden> <header>...)
function(crowdsynth_layer_probe layer expect)
  string(MAKE_C_IDENTIFIER "${layer}_${expect}_${ARGN}" id)
  set(source ${CROWDSYNTH_PROBE_DIR}/${id}.cpp)
  set(text "// Layer probe: ${layer} includes ${ARGN} (${expect}).\n")
  foreach(header ${ARGN})
    string(APPEND text "#include \"${header}\"\n")
  endforeach()
  file(WRITE ${source} "${text}")
  set(probe layer_probe_${id})
  add_library(${probe} OBJECT EXCLUDE_FROM_ALL ${source})
  target_link_libraries(${probe} PRIVATE ${layer})
  list(GET ARGN 0 first)
  add_test(NAME layers/${layer}/${expect}/${first}
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DTARGET=${probe} -DEXPECT=${expect}
            "-DHEADER=${first}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_probe.cmake)
  # One build tool at a time in the build folder.
  set_tests_properties(layers/${layer}/${expect}/${first} PROPERTIES RESOURCE_LOCK build_folder
    LABELS layers)
endfunction()

crowdsynth_layer_probe(crowdsynth_base allowed base/input_error.h shared/render_layout.h)
crowdsynth_layer_probe(crowdsynth_base forbidden anim/skeleton.h)
crowdsynth_layer_probe(crowdsynth_anim allowed anim/clip_playback.h base/input_error.h)
crowdsynth_layer_probe(crowdsynth_anim forbidden io/bvh.h)
crowdsynth_layer_probe(crowdsynth_io allowed io/bvh_playback.h anim/skeleton.h)
crowdsynth_layer_probe(crowdsynth_io forbidden crowd/scene.h)
crowdsynth_layer_probe(crowdsynth_crowd allowed crowd/scene.h io/model_file.h)
crowdsynth_layer_probe(crowdsynth_crowd forbidden vk/context.h)
crowdsynth_layer_probe(crowdsynth_vk allowed vk/context.h base/input_error.h)
crowdsynth_layer_probe(crowdsynth_vk forbidden anim/skeleton.h)
crowdsynth_layer_probe(crowdsynth_gpu_passes allowed gpu/gpu_crowd_animation.h vk/buffer.h)
crowdsynth_layer_probe(crowdsynth_gpu_passes forbidden render/camera.h)
crowdsynth_layer_probe(crowdsynth_gpu_passes forbidden io/bvh.h)
crowdsynth_layer_probe(crowdsynth_render allowed render/animated_crowd_renderer.h gpu/gpu_crowd_animation.h)
crowdsynth_layer_probe(crowdsynth_render forbidden crowd/scene.h)
crowdsynth_layer_probe(crowdsynth_render forbidden app/cli.h)
crowdsynth_layer_probe(crowdsynth_viewer allowed app/viewer/view_scene.h crowd/scene_runner.h)
crowdsynth_layer_probe(crowdsynth_viewer forbidden app/render_scene.h)
# The learner is offline: no Vulkan, no CLI.
crowdsynth_layer_probe(crowdsynth_learn forbidden vk/context.h)
crowdsynth_layer_probe(crowdsynth_learn forbidden app/command.h)
