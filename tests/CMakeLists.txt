# One GoogleTest executable and one CTest entry per tests/<module>/<unit>_test.cpp.
# The module decides the library it links: io/anim/crowd -> core, vk/gpu/render -> gpu,
# app -> the CLI's library (on the GPU setup), learning -> learn. GPU tests run on lavapipe (pinned with VK_DRIVER_FILES) with validation on.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB LVP_ICD /usr/share/vulkan/icd.d/lvp_icd.*.json)
list(GET LVP_ICD 0 CROWDSYNTH_LAVAPIPE_ICD)
set(CROWDSYNTH_LAVAPIPE_ICD ${CROWDSYNTH_LAVAPIPE_ICD} PARENT_SCOPE)

file(GLOB SUPPORT_SOURCES CONFIGURE_DEPENDS support/*.cpp)
add_library(crowdsynth_test_support STATIC ${SUPPORT_SOURCES})
target_include_directories(crowdsynth_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(crowdsynth_test_support PUBLIC crowdsynth_core GTest::gtest PRIVATE crowdsynth_warnings)
target_compile_definitions(crowdsynth_test_support PUBLIC
  CROWDSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CROWDSYNTH_BINARY_DIR="${PROJECT_BINARY_DIR}")

file(GLOB GPU_SUPPORT_SOURCES CONFIGURE_DEPENDS support/gpu/*.cpp)
add_library(crowdsynth_gpu_test_support INTERFACE)
if(GPU_SUPPORT_SOURCES)
  add_library(crowdsynth_gpu_test_support_impl STATIC ${GPU_SUPPORT_SOURCES})
  target_link_libraries(crowdsynth_gpu_test_support_impl PUBLIC crowdsynth_test_support
    crowdsynth_gpu PRIVATE crowdsynth_warnings)
  target_link_libraries(crowdsynth_gpu_test_support INTERFACE crowdsynth_gpu_test_support_impl)
else()
  target_link_libraries(crowdsynth_gpu_test_support INTERFACE crowdsynth_test_support crowdsynth_gpu)
endif()

# CROWDSYNTH_VALIDATION=sync: core validation plus synchronization validation (hazards between
# commands); any message fails the test (support/gpu/vk_test_context.h).
set(GPU_TEST_ENV "VK_DRIVER_FILES=${CROWDSYNTH_LAVAPIPE_ICD}" "CROWDSYNTH_VALIDATION=sync"
  "VK_LOADER_LAYERS_DISABLE=" "LP_NUM_THREADS=2")

# tests/learning mirrors learning/'s stage folders (tests/learning/<stage>/<unit>_test.cpp); its
# tests keep the names learning/<unit>.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS */*_test.cpp learning/*/*_test.cpp)
foreach(src ${TEST_SOURCES})
  get_filename_component(unit ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(module ${dir} NAME)
  get_filename_component(parent ${dir} DIRECTORY)
  get_filename_component(parent ${parent} NAME)
  if(parent STREQUAL "learning")
    set(module learning)
  endif()
  set(target ${module}_${unit})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE GTest::gtest_main crowdsynth_warnings)
  if(module STREQUAL "vk" OR module STREQUAL "gpu" OR module STREQUAL "render")
    target_link_libraries(${target} PRIVATE crowdsynth_gpu_test_support)
    add_test(NAME ${module}/${unit} COMMAND ${target})
    set_tests_properties(${module}/${unit} PROPERTIES ENVIRONMENT "${GPU_TEST_ENV}" LABELS gpu)
  elseif(module STREQUAL "app")
    # CLI-layer units (scene_run and friends) that render: the app library on the GPU test setup.
    target_link_libraries(${target} PRIVATE crowdsynth_app crowdsynth_gpu_test_support)
    add_test(NAME ${module}/${unit} COMMAND ${target})
    set_tests_properties(${module}/${unit} PROPERTIES ENVIRONMENT "${GPU_TEST_ENV}" LABELS gpu)
  elseif(module STREQUAL "learning")
    target_link_libraries(${target} PRIVATE crowdsynth_test_support crowdsynth_learn)
    add_test(NAME ${module}/${unit} COMMAND ${target})
  else()
    target_link_libraries(${target} PRIVATE crowdsynth_test_support)
    add_test(NAME ${module}/${unit} COMMAND ${target})
  endif()
  set_tests_properties(${module}/${unit} PROPERTIES WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    SKIP_RETURN_CODE 77 TIMEOUT 900)
endforeach()

# The longest scene-scale behaviour and learner statistics run in the Release pass only: under
# ASan + UBSan each takes 35-115 s (10x its Release time) and runs the same code as the shorter
# tests that stay in the sanitizer pass. This keeps CI near 30 minutes on 2 cores (stop 33's CI,
# before this list grew, took 41 minutes). Release-only:
# - the 200-character crossing (45 s simulated, in navigation_test, crowd_arrival_test and
#   crowd_ground_test) and the 1,000-character march and lattice falling into step (8 s);
#   the default, emotions and knights scenes and the smaller crowds stay;
# - the anechoic fitter's statistics over many seeds and reorderings, its determinism across
#   threads and its noisy, short and weighted variants; its clean single fits stay.
if(CROWDSYNTH_SANITIZE)
  set_property(TEST crowd/navigation_test APPEND PROPERTY ENVIRONMENT
    "GTEST_FILTER=-Navigation.CrowdOf200CrossingStaysUnderTheMeasuredCollisionBound")
  set_property(TEST crowd/crowd_behaviour_test APPEND PROPERTY ENVIRONMENT
    "GTEST_FILTER=-Synchronization.ThousandCoupledCharactersFallIntoStep:Synchronization.TheMarchKeepsItsPaceWhileFallingIntoStep")
  set_property(TEST crowd/crowd_arrival_test APPEND PROPERTY ENVIRONMENT
    "GTEST_FILTER=-CrowdArrival.BodiesNeverOverlapInADenseCrossing")
  set_property(TEST crowd/crowd_ground_test APPEND PROPERTY ENVIRONMENT
    "GTEST_FILTER=-SkinnedFeet.CrossingStandsOnTheGround")
  set_property(TEST learning/anechoic_test APPEND PROPERTY ENVIRONMENT
    "GTEST_FILTER=-Anechoic.SuccessRateOverSeeds:Anechoic.NeverWorseThanTheInstantaneousModel:Anechoic.DofOrderDoesNotMatter:Anechoic.SameSeedIsBitwiseIdenticalAndThreadCountDoesNotMatter:Anechoic.GroupWeightActsAsRepeatedTrials:Anechoic.RecoversWithNoise:Anechoic.RecoversWithFewSamples")
  # The planted-mixture searches: the 3-source cases, 1 seed each instead of 10 and 6 (each fit
  # ~10x slower there), and a VAF floor of 0.99 (clang's rounding lands in other local minima;
  # see the test); the 4-source searches run the same code.
  set_property(TEST learning/anechoic_planted_test APPEND PROPERTY ENVIRONMENT
    "CROWDSYNTH_PLANTED_SEEDS=1" "CROWDSYNTH_PLANTED_MIN_VAF=0.99"
    "GTEST_FILTER=-AnechoicPlanted.FourSources*")
  # The stadium (480 steps of 10,000 characters) and march (600 steps of 1,000) goldens likewise;
  # the five smaller shipped scenes keep the sanitizer pass's render path covered.
  set_property(TEST app/shipped_scenes_golden_test APPEND PROPERTY ENVIRONMENT
    "GTEST_FILTER=-Scenes/ShippedScenesGolden.FrameMatchesItsGolden/stadium:Scenes/ShippedScenesGolden.FrameMatchesItsGolden/march")
endif()

# Under CROWDSYNTH_SANITIZE (build-asan/, build-fuzz/) every test gets the sanitizer options:
# abort on the first report, leak checking on, and the suppressions of tools/sanitizers/lsan.supp
# (Vulkan validation layer and driver only, see there; src/vk/context.cpp keeps both mapped in
# sanitizer builds so that LeakSanitizer can name them). No UBSan suppressions.
# Called at the end of each tests folder (set_property(TEST) only sees the folder's own tests).
function(crowdsynth_sanitizer_env)
  if(NOT CROWDSYNTH_SANITIZE)
    return()
  endif()
  get_property(all DIRECTORY PROPERTY TESTS)
  if(all)
    set_property(TEST ${all} APPEND PROPERTY ENVIRONMENT
      "ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tools/sanitizers/lsan.supp:print_suppressions=0"
      "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
endfunction()

# tools/long_functions.py: no function in src/ over 80 lines and no constructor over 60 but those
# of tools/long_functions_allowed.txt (each with its reason; a stale entry fails too). The fixture
# tests prove the scan finds a function and a constructor one line over their limits, and
# reports an allow-list entry that matches nothing.
find_program(CROWDSYNTH_PYTHON3 python3)
if(CROWDSYNTH_PYTHON3)
  set(long_functions ${CROWDSYNTH_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/long_functions.py)
  set(long_fixture tests/data/long_functions)
  add_test(NAME style/long_functions
    COMMAND ${long_functions} --function-limit 80 --constructor-limit 60
            --allow tools/long_functions_allowed.txt src
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME style/long_functions_finds_one_line_over
    COMMAND ${long_functions} ${long_fixture}/long_function.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(style/long_functions_finds_one_line_over PROPERTIES PASS_REGULAR_EXPRESSION
    "81 +80 +function +[^\n]*long_function.cpp:10 +eighty_one_lines +OVER\n +61 +60 +constructor +[^\n]*long_function.cpp:95 +Widget::Widget +OVER\n2 over the limit")
  add_test(NAME style/long_functions_refuses_a_stale_entry
    COMMAND ${long_functions} --allow ${long_fixture}/stale_allowed.txt ${long_fixture}/long_function.cpp
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(style/long_functions_refuses_a_stale_entry PROPERTIES PASS_REGULAR_EXPRESSION
    "eighty_one_lines +allowed\n[^\n]*Widget::Widget +OVER\nallow-list entry matches no function over its limit: [^\n]*long_function.cpp renamed_away\n")
  set_tests_properties(style/long_functions style/long_functions_finds_one_line_over
    style/long_functions_refuses_a_stale_entry PROPERTIES LABELS style)
endif()

add_subdirectory(app)
add_subdirectory(layers)
crowdsynth_sanitizer_env()
