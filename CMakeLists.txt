cmake_minimum_required(VERSION 3.25)
project(crowdsynth VERSION 0.1.0 LANGUAGES CXX C)

# Layers (see docs/architecture.md and docs/layers.md): core (no Vulkan) <- gpu (Vulkan) <- viewer
# <- app; learn is offline and only the app links it. Each folder of src/ is its own library, which
# sees only the folders of the layers below it (cmake/layers.cmake; tests/layers/ checks it). Each
# directory's sources are listed by a glob so that adding a
# .cpp file needs no CMake edit; CONFIGURE_DEPENDS re-globs on every build.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CROWDSYNTH_WERROR "Treat warnings as errors" ON)
option(CROWDSYNTH_BUILD_TESTS "Build the test suite" ON)
option(CROWDSYNTH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

add_library(crowdsynth_warnings INTERFACE)
# -Wno-missing-field-initializers: the Vulkan idiom `VkFooCreateInfo ci{VK_STRUCTURE_TYPE_...}`
# value-initializes every other member on purpose.
# -Wno-restrict: GCC 12 reports false -Wrestrict errors inside std::string concatenation at -O3
# (GCC bug 105651).
target_compile_options(crowdsynth_warnings INTERFACE -Wall -Wextra -Wno-missing-field-initializers)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(crowdsynth_warnings INTERFACE -Wno-restrict)
endif()
if(CROWDSYNTH_WERROR)
  target_compile_options(crowdsynth_warnings INTERFACE -Werror)
endif()
option(CROWDSYNTH_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; implies the sanitizers)" OFF)
if(CROWDSYNTH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CROWDSYNTH_FUZZ=ON needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(CROWDSYNTH_SANITIZE ON)
  # Coverage instrumentation for every library the targets link; -fsanitize=fuzzer (libFuzzer's
  # main) is added to the fuzz executables only (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# ASan + UBSan for everything built in this folder (build-asan/, build-fuzz/); UBSan findings
# abort instead of printing and continuing, so a test or fuzz target fails on them. Line tables
# only, for symbolized reports at little compile cost.
# -O1 instead of Release's -O3: what the ASan documentation recommends ("reasonable performance"),
# and it compiles faster, which matters on the 2-core CI machine that builds this tree twice.
if(CROWDSYNTH_SANITIZE)
  string(REPLACE "-O3" "-O1" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
  string(REPLACE "-O3" "-O1" CMAKE_C_FLAGS_RELEASE "${CMAKE_C_FLAGS_RELEASE}")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)  # crc32_z: the model and state files' section checksums
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # PNG output's deflate and CRC-32
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR NAMES svm.h PATH_SUFFIXES libsvm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED)
find_library(STB_LIBRARY NAMES stb REQUIRED)
find_path(STB_INCLUDE_DIR NAMES stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_program(GLSLANG_VALIDATOR NAMES glslangValidator REQUIRED)

# --- shaders: GLSL -> SPIR-V at build time, depending on the shared layout headers -------------
file(GLOB CROWDSYNTH_SHADER_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag
  ${PROJECT_SOURCE_DIR}/shaders/*.comp)
file(GLOB CROWDSYNTH_SHADER_HEADERS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shaders/shared/*.h ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(CROWDSYNTH_SPIRV_DIR ${PROJECT_BINARY_DIR}/shaders)
set(CROWDSYNTH_SPIRV_FILES)
foreach(src ${CROWDSYNTH_SHADER_SOURCES})
  get_filename_component(name ${src} NAME)
  set(spv ${CROWDSYNTH_SPIRV_DIR}/${name}.spv)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CROWDSYNTH_SPIRV_DIR}
    COMMAND ${GLSLANG_VALIDATOR} --quiet -V --target-env vulkan1.2 -I${PROJECT_SOURCE_DIR}/shaders
            -o ${spv} ${src}
    DEPENDS ${src} ${CROWDSYNTH_SHADER_HEADERS}
    COMMENT "glslangValidator ${name}"
    VERBATIM)
  list(APPEND CROWDSYNTH_SPIRV_FILES ${spv})
endforeach()
add_custom_target(crowdsynth_shaders DEPENDS ${CROWDSYNTH_SPIRV_FILES})

# SPIR-V is embedded into the binary (so the installed program needs no shader folder):
# cmake/embed_spirv.cmake writes one C++ source with every module as a uint32_t array.
set(CROWDSYNTH_SPIRV_CPP ${PROJECT_BINARY_DIR}/generated/spirv_modules.cpp)
add_custom_command(
  OUTPUT ${CROWDSYNTH_SPIRV_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${CROWDSYNTH_SPIRV_CPP} -DSPIRV_DIR=${CROWDSYNTH_SPIRV_DIR}
          "-DFILES=${CROWDSYNTH_SPIRV_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_spirv.cmake
  DEPENDS ${CROWDSYNTH_SPIRV_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_spirv.cmake
  COMMENT "embedding SPIR-V modules"
  VERBATIM)

# --- core: base, anim, io, crowd (no Vulkan, no learner) ------------------------------------
# One library a folder, each linking only the layers below it (cmake/layers.cmake):
#   base   InputError; the shared GPU/host layouts (shaders/shared/, plain structs)
#   anim   skeletons, meshes, the synergy model and its CPU evaluation: the runtime data types
#   io     loaders and writers: files <-> anim types (so io sits above anim, not below it)
#   crowd  scenes, navigation, coupling: characters in a scene, animated by anim, read by io
include(cmake/layers.cmake)
add_library(crowdsynth_base INTERFACE)
crowdsynth_layer_root(crowdsynth_base base)
target_include_directories(crowdsynth_base INTERFACE shaders)
target_link_libraries(crowdsynth_base INTERFACE glm::glm)
target_compile_definitions(crowdsynth_base INTERFACE GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS
  GLM_ENABLE_EXPERIMENTAL)

file(GLOB CROWDSYNTH_ANIM_SOURCES CONFIGURE_DEPENDS src/anim/*.cpp)
add_library(crowdsynth_anim STATIC ${CROWDSYNTH_ANIM_SOURCES})
crowdsynth_layer_root(crowdsynth_anim anim)
target_link_libraries(crowdsynth_anim PUBLIC crowdsynth_base meshoptimizer::meshoptimizer
  PRIVATE crowdsynth_warnings)

file(GLOB CROWDSYNTH_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
add_library(crowdsynth_io STATIC ${CROWDSYNTH_IO_SOURCES})
crowdsynth_layer_root(crowdsynth_io io)
target_include_directories(crowdsynth_io PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(crowdsynth_io PUBLIC crowdsynth_anim Threads::Threads nlohmann_json::nlohmann_json
  TinyGLTF::TinyGLTF ${STB_LIBRARY} PkgConfig::LIBDEFLATE ZLIB::ZLIB PRIVATE crowdsynth_warnings)

file(GLOB CROWDSYNTH_CROWD_SOURCES CONFIGURE_DEPENDS src/crowd/*.cpp)
add_library(crowdsynth_crowd STATIC ${CROWDSYNTH_CROWD_SOURCES})
crowdsynth_layer_root(crowdsynth_crowd crowd)
target_link_libraries(crowdsynth_crowd PUBLIC crowdsynth_io Threads::Threads PRIVATE crowdsynth_warnings)

# The whole core, for the learner, tests and tools that use any of it.
add_library(crowdsynth_core INTERFACE)
target_link_libraries(crowdsynth_core INTERFACE crowdsynth_crowd)
# The navigation pair kernels (src/crowd/pair_kernel.h): no fused multiply-add in either, so the
# four- and eight-lane back ends round alike; the eight-lane unit alone is built for AVX2 and is
# only called where the CPU has it (checked at run time).
set_property(SOURCE src/crowd/pair_kernel_lanes4.cpp src/crowd/pair_kernel_lanes8.cpp APPEND PROPERTY
  COMPILE_OPTIONS -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_property(SOURCE src/crowd/pair_kernel_lanes8.cpp APPEND PROPERTY COMPILE_OPTIONS -mavx2 -mpopcnt)
endif()
# GCC turns the kernel's copies of grid rows (a lane group at a time, ~5 candidates a row) into
# calls to memcpy: 13 % of the samples of navigation_bench's profile at 100,000 characters (perf).
set_property(SOURCE src/crowd/pair_kernel_lanes8.cpp APPEND PROPERTY COMPILE_OPTIONS
  $<$<CXX_COMPILER_ID:GNU>:-fno-tree-loop-distribute-patterns>)
# Built-in character names ("knight") resolve to assets/characters/<name>.json of the source tree.
set_property(SOURCE src/io/character_file.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  CROWDSYNTH_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

# --- gpu: Vulkan core, GPU passes, renderer ---------------------------------------------------
#   vk      Vulkan wrappers (RAII handles, context, buffers, pipelines): nothing of the crowd
#   gpu     the compute passes that animate characters: anim data in GPU buffers
#   render  cameras, culling, shadows, drawing: above gpu, whose skin matrices it draws
# None of them sees io/ or crowd/: files and scenes reach the GPU through the app's scene runner.
file(GLOB CROWDSYNTH_VK_SOURCES CONFIGURE_DEPENDS src/vk/*.cpp)
add_library(crowdsynth_vk STATIC ${CROWDSYNTH_VK_SOURCES} ${CROWDSYNTH_SPIRV_CPP})
add_dependencies(crowdsynth_vk crowdsynth_shaders)
crowdsynth_layer_root(crowdsynth_vk vk)
target_link_libraries(crowdsynth_vk PUBLIC crowdsynth_base Vulkan::Vulkan PRIVATE crowdsynth_warnings)

file(GLOB CROWDSYNTH_GPU_PASS_SOURCES CONFIGURE_DEPENDS src/gpu/*.cpp)
add_library(crowdsynth_gpu_passes STATIC ${CROWDSYNTH_GPU_PASS_SOURCES})
crowdsynth_layer_root(crowdsynth_gpu_passes gpu)
target_link_libraries(crowdsynth_gpu_passes PUBLIC crowdsynth_vk crowdsynth_anim PRIVATE crowdsynth_warnings)

file(GLOB CROWDSYNTH_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)
add_library(crowdsynth_render STATIC ${CROWDSYNTH_RENDER_SOURCES})
crowdsynth_layer_root(crowdsynth_render render)
target_include_directories(crowdsynth_render PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(crowdsynth_render PUBLIC crowdsynth_gpu_passes PRIVATE crowdsynth_warnings)

# The GPU layers with the core, for the app, tests and tools.
add_library(crowdsynth_gpu INTERFACE)
target_link_libraries(crowdsynth_gpu INTERFACE crowdsynth_render crowdsynth_core)

# --- learn: offline learner (Eigen, FFTW, libsvm) ---------------------------------------------
# One folder per stage (docs/learner.md): data/ (mocap -> trials),
# demixing/ (anechoic, PCA, FastICA), primitives/ (source maps, LUT, model), report/, pipeline/.
file(GLOB CROWDSYNTH_LEARN_SOURCES CONFIGURE_DEPENDS learning/*/*.cpp)
add_library(crowdsynth_learn STATIC ${CROWDSYNTH_LEARN_SOURCES})
target_include_directories(crowdsynth_learn PUBLIC learning ${LIBSVM_INCLUDE_DIR})
target_link_libraries(crowdsynth_learn PUBLIC crowdsynth_core Eigen3::Eigen PkgConfig::FFTW3
  ${LIBSVM_LIBRARY} PRIVATE crowdsynth_warnings)

# --- app: the crowdsynth command line ----------------------------------------------------------
file(GLOB CROWDSYNTH_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
# The default model (assets/default_model.csm, written by `crowdsynth learn`) is embedded, so the
# main job needs neither ../shared nor the assets folder at run time.
set(CROWDSYNTH_DEFAULT_MODEL ${PROJECT_SOURCE_DIR}/assets/default_model.csm)
set(CROWDSYNTH_DEFAULT_MODEL_CPP ${PROJECT_BINARY_DIR}/generated/default_model.cpp)
add_custom_command(
  OUTPUT ${CROWDSYNTH_DEFAULT_MODEL_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CROWDSYNTH_DEFAULT_MODEL} -DOUT=${CROWDSYNTH_DEFAULT_MODEL_CPP}
          -DSYMBOL=default_model_bytes -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${CROWDSYNTH_DEFAULT_MODEL} ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "embedding the default model"
  VERBATIM)
# The default scene (assets/scenes/default.json) is embedded the same way: `crowdsynth render`
# without --bvh/--scene/--model renders it.
set(CROWDSYNTH_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/assets/scenes/default.json)
set(CROWDSYNTH_DEFAULT_SCENE_CPP ${PROJECT_BINARY_DIR}/generated/default_scene.cpp)
add_custom_command(
  OUTPUT ${CROWDSYNTH_DEFAULT_SCENE_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CROWDSYNTH_DEFAULT_SCENE} -DOUT=${CROWDSYNTH_DEFAULT_SCENE_CPP}
          -DSYMBOL=default_scene_bytes -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${CROWDSYNTH_DEFAULT_SCENE} ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "embedding the default scene"
  VERBATIM)
# Everything but main() is a library, so the fuzz targets (tests/fuzz) can parse a command line
# without running it.
list(REMOVE_ITEM CROWDSYNTH_APP_SOURCES ${PROJECT_SOURCE_DIR}/src/app/main.cpp)
# The interactive viewer (src/app/viewer/): the GPU layers and a scene runner in a window; the
# only target that links GLFW. It sits under the commands (cmd_view.cpp runs it), not over them.
file(GLOB CROWDSYNTH_VIEWER_SOURCES CONFIGURE_DEPENDS src/app/viewer/*.cpp)
add_library(crowdsynth_viewer STATIC ${CROWDSYNTH_VIEWER_SOURCES})
crowdsynth_layer_root(crowdsynth_viewer app/viewer)
target_link_libraries(crowdsynth_viewer PUBLIC crowdsynth_gpu PRIVATE PkgConfig::GLFW3 crowdsynth_warnings)

add_library(crowdsynth_app STATIC ${CROWDSYNTH_APP_SOURCES} ${CROWDSYNTH_DEFAULT_MODEL_CPP}
  ${CROWDSYNTH_DEFAULT_SCENE_CPP})
crowdsynth_layer_root(crowdsynth_app app)
target_link_libraries(crowdsynth_app PUBLIC crowdsynth_viewer crowdsynth_gpu crowdsynth_learn CLI11::CLI11
  PRIVATE crowdsynth_warnings)
target_compile_definitions(crowdsynth_app PRIVATE CROWDSYNTH_VERSION="${PROJECT_VERSION}")
add_executable(crowdsynth src/app/main.cpp)
target_link_libraries(crowdsynth PRIVATE crowdsynth_app crowdsynth_warnings)

# --- tools: measurement and maintenance programs, one per tools/*.cpp ---------------------------
file(GLOB CROWDSYNTH_TOOL_SOURCES CONFIGURE_DEPENDS tools/*.cpp)
foreach(src ${CROWDSYNTH_TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE crowdsynth_app crowdsynth_gpu crowdsynth_learn crowdsynth_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
endforeach()

if(CROWDSYNTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CROWDSYNTH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
