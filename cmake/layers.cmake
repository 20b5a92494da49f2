# One-way layers, enforced by include roots. Each layer is a library whose public include root
# (build/layers/<target>/) holds a symlink to its own source folder only; a library sees the
# folders of the layers it links (their roots travel with the link) and no others, so a header
# of a higher layer is "No such file" in a lower one. tests/layers/ proves it for every layer.
#
# crowdsynth_layer_root(<target> <folder>...): <folder> relative to src/ ("anim", "app/viewer").
function(crowdsynth_layer_root target)
  set(root ${PROJECT_BINARY_DIR}/layers/${target})
  foreach(folder ${ARGN})
    get_filename_component(parent ${root}/${folder} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(REMOVE ${root}/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${folder} ${root}/${folder} SYMBOLIC)
  endforeach()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()
