# GoogleTest suites, one binary per area, each test registered with CTest.
include(GoogleTest)
set(MOCAP_FIXTURES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
# Real motion capture beside the checkout; tests that need it skip when it is absent.
get_filename_component(MOCAP_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
# Tests that start a target program through a shell prefix it with this: in a cross build, the
# emulator that CTest itself runs the test binaries under (qemu-user; no binfmt_misc is assumed).
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " MOCAP_TARGET_LAUNCHER)
if(MOCAP_TARGET_LAUNCHER)
  string(APPEND MOCAP_TARGET_LAUNCHER " ")
endif()

# Under qemu-user a frame through the pose network takes ~1.5 s: tests that run it over whole
# simulated takes skip there (GTEST_SKIP, saying so) and run natively; the network's own suite
# (tests/keypoints, the photograph) and one short take on it run under emulation too.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  set(MOCAP_UNDER_EMULATION 1)
else()
  set(MOCAP_UNDER_EMULATION 0)
endif()

# mocap_test_suite(NAME DIR [SHARDS N] LIBRARIES...): one binary of DIR/*_test.cc. Natively each
# test is a CTest test of its own. Under qemu-user a start of a binary that links OpenCV costs
# ~0.7 s (its 276 shared libraries relocated by an emulated ld.so), a fifth of the suite's time
# when paid per test: there the binary runs as N GoogleTest shards (GTEST_TOTAL_SHARDS and
# GTEST_SHARD_INDEX; every test still runs, and gtest names each one that fails or skips).
function(mocap_test_suite name dir)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "SHARDS" "")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main
                                        mocap_warnings)
  target_compile_definitions(${name} PRIVATE MOCAP_FIXTURES_DIR="${MOCAP_FIXTURES_DIR}"
                                             MOCAP_SHARED_DATA_DIR="${MOCAP_SHARED_DATA_DIR}"
                                             MOCAP_UNDER_EMULATION=${MOCAP_UNDER_EMULATION})
  if(NOT MOCAP_UNDER_EMULATION)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
    return()
  endif()
  if(NOT arg_SHARDS)
    set(arg_SHARDS 1)
  endif()
  math(EXPR last "${arg_SHARDS} - 1")
  foreach(i RANGE ${last})
    set(test ${name}.shard_${i}_of_${arg_SHARDS})
    add_test(NAME ${test} COMMAND ${name})
    set_tests_properties(${test} PROPERTIES
                         ENVIRONMENT "GTEST_TOTAL_SHARDS=${arg_SHARDS};GTEST_SHARD_INDEX=${i}")
  endforeach()
endfunction()

mocap_test_suite(mocap_core_tests core SHARDS 2 mocap_core)
# The pose network (core keypoints/): the shipped models, a real photograph, synthetic models
# (tests/support/tiny_tflite.h); mocap_eval brings the allocation counter.
mocap_test_suite(mocap_keypoints_tests keypoints SHARDS 4 mocap_core mocap_eval opencv_imgcodecs opencv_imgproc)
target_include_directories(mocap_keypoints_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_include_directories(mocap_keypoints_tests SYSTEM PRIVATE ${FLATBUFFERS_INCLUDE_DIR})
target_compile_definitions(mocap_keypoints_tests PRIVATE MOCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mocap_test_suite(mocap_eval_tests eval SHARDS 4 mocap_eval)
# eval_command_test.cc runs `mocap eval` against run_eval with the box's priors.
target_compile_definitions(mocap_eval_tests PRIVATE MOCAP_CLI_COMMAND="${MOCAP_TARGET_LAUNCHER}$<TARGET_FILE:mocap>"
                           MOCAP_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(mocap_eval_tests mocap)
target_include_directories(mocap_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_include_directories(mocap_eval_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
# The simulated camera; mocap_eval brings the allocation counter. The solids' geometry is tested
# through the library's internal header.
mocap_test_suite(mocap_sim_tests sim mocap_sim mocap_eval opencv_imgproc)
target_include_directories(mocap_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/platform/sim/src)

# The command line: clear failures, and the install layout.
add_test(NAME mocap_cli.missing_file_fails COMMAND mocap eval --bvh ${CMAKE_BINARY_DIR}/no-such.bvh)
set_tests_properties(mocap_cli.missing_file_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME mocap_cli.eval_on_fixture COMMAND mocap eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh --body full --json)
set_tests_properties(mocap_cli.eval_on_fixture PROPERTIES PASS_REGULAR_EXPRESSION "\"flip_accuracy\"")
add_test(NAME mocap_cli.install COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${CMAKE_BINARY_DIR}/test-install)
# The installed binary finds its data (models, prior, skin model): a bench run on a 1 s clip.
add_test(NAME mocap_cli.installed_binary_runs COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} ${CMAKE_BINARY_DIR}/test-install/bin/mocap bench --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh --repeats 1 --exhaustive-frames 2 --keypoint-frames 2)
set_tests_properties(mocap_cli.install PROPERTIES FIXTURES_SETUP installed)
set_tests_properties(mocap_cli.installed_binary_runs PROPERTIES FIXTURES_REQUIRED installed PASS_REGULAR_EXPRESSION "allocations_per_frame")
# mocap mirror-check on a clip the test renders (the simulated dancer: only that it measures).
add_test(NAME mocap_cli.render_video COMMAND mocap render --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh --out ${CMAKE_BINARY_DIR}/mirror_check.avi --frames 6)
set_tests_properties(mocap_cli.render_video PROPERTIES FIXTURES_SETUP rendered_video)
add_test(NAME mocap_cli.mirror_check_runs COMMAND mocap mirror-check ${CMAKE_BINARY_DIR}/mirror_check.avi --json)
set_tests_properties(mocap_cli.mirror_check_runs PROPERTIES FIXTURES_REQUIRED rendered_video PASS_REGULAR_EXPRESSION "\"difference_x_px\"")
add_test(NAME mocap_cli.mirror_check_not_a_video_fails COMMAND mocap mirror-check ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(mocap_cli.mirror_check_not_a_video_fails PROPERTIES WILL_FAIL TRUE)
# The pose priors from the command line: the shipped prior and the anatomical terms in mocap eval,
# and training a prior from a fixture clip.
add_test(NAME mocap_cli.eval_with_priors COMMAND mocap eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh --body full --prior ${PROJECT_SOURCE_DIR}/data/prior/cmu_pose_prior.bin --anatomy --json --no-baselines)
set_tests_properties(mocap_cli.eval_with_priors PROPERTIES PASS_REGULAR_EXPRESSION "\"flip_accuracy\"")
add_test(NAME mocap_cli.eval_adapts_the_prior_to_named_terms COMMAND mocap eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh --init truth --paper --prior ${PROJECT_SOURCE_DIR}/data/prior/cmu_pose_prior.bin --prior-adapt-terms neck-head,neck-waist --json --no-baselines)
set_tests_properties(mocap_cli.eval_adapts_the_prior_to_named_terms PROPERTIES PASS_REGULAR_EXPRESSION "\"terms\": \\[[ \n]*\"neck-head\",[ \n]*\"neck-waist\"")
add_test(NAME mocap_cli.eval_bad_prior_adapt_term_fails COMMAND mocap eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh --init truth --prior ${PROJECT_SOURCE_DIR}/data/prior/cmu_pose_prior.bin --prior-adapt-terms neck-tail)
set_tests_properties(mocap_cli.eval_bad_prior_adapt_term_fails PROPERTIES PASS_REGULAR_EXPRESSION "--prior-adapt-terms: no link neck-tail")
add_test(NAME mocap_cli.prior_train_on_fixture COMMAND mocap prior-train --bvh ${MOCAP_FIXTURES_DIR}/cmu_02_03_excerpt.bvh --out ${CMAKE_BINARY_DIR}/fixture_prior.bin)
set_tests_properties(mocap_cli.prior_train_on_fixture PROPERTIES PASS_REGULAR_EXPRESSION "\"frames\"")
# `mocap prior-score`: the shipped prior alone tells most signs of a training excerpt's true
# poses (one link at a time, the others known), and there must be something to score.
add_test(NAME mocap_cli.prior_score_on_fixture COMMAND mocap prior-score --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh
         --prior ${PROJECT_SOURCE_DIR}/data/prior/cmu_pose_prior.bin --body upper)
set_tests_properties(mocap_cli.prior_score_on_fixture PROPERTIES PASS_REGULAR_EXPRESSION "\"mean_one_link\": 0\\.[89]")
add_test(NAME mocap_cli.prior_score_without_a_prior_fails COMMAND mocap prior-score --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh)
set_tests_properties(mocap_cli.prior_score_without_a_prior_fails PROPERTIES PASS_REGULAR_EXPRESSION "nothing to score")
add_test(NAME mocap_cli.eval_with_bad_prior_fails COMMAND mocap eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh --prior ${MOCAP_FIXTURES_DIR}/SOURCE.md)
set_tests_properties(mocap_cli.eval_with_bad_prior_fails PROPERTIES WILL_FAIL TRUE)

# `mocap render` on the bundled CMU excerpt: a short video and its truth; and clear failures.
add_test(NAME mocap_cli.render_fixture COMMAND mocap render --bvh ${MOCAP_FIXTURES_DIR}/cmu_05_02_excerpt.bvh
         --out ${CMAKE_BINARY_DIR}/render-test.avi --truth ${CMAKE_BINARY_DIR}/render-test.csv --frames 5 --body full)
set_tests_properties(mocap_cli.render_fixture PROPERTIES PASS_REGULAR_EXPRESSION "5 frames, 640x480"
                     FIXTURES_SETUP rendered)
add_test(NAME mocap_cli.render_truth_has_header COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_BINARY_DIR}/render-test.csv)
set_tests_properties(mocap_cli.render_truth_has_header PROPERTIES FIXTURES_REQUIRED rendered
                     PASS_REGULAR_EXPRESSION "^frame,sequence,time_s,repeated,head_u,head_v,head_visible,.*,right_ankle_visible.0,0,0.000000,0,.*.4,4,0.133333,0,")
add_test(NAME mocap_cli.render_unwritable_output_fails COMMAND mocap render --bvh ${MOCAP_FIXTURES_DIR}/cmu_05_02_excerpt.bvh
         --out ${CMAKE_BINARY_DIR}/no-such-dir/x.avi --frames 1)
set_tests_properties(mocap_cli.render_unwritable_output_fails PROPERTIES PASS_REGULAR_EXPRESSION "cannot write video")
add_test(NAME mocap_cli.render_bad_skin_fails COMMAND mocap render --bvh ${MOCAP_FIXTURES_DIR}/cmu_05_02_excerpt.bvh
         --out ${CMAKE_BINARY_DIR}/x.avi --skin beige)
set_tests_properties(mocap_cli.render_bad_skin_fails PROPERTIES PASS_REGULAR_EXPRESSION "unknown skin tone 'beige'")

# The shipped skin palette is what scripts/derive-skin-palette makes of the shared skin samples
# (only where they are present; a fresh clone has the JSON alone).
set(MOCAP_SKIN_SAMPLES ${MOCAP_SHARED_DATA_DIR}/skin/uci_skin_segmentation/Skin_NonSkin.txt)
find_program(MOCAP_PYTHON3 python3)
if(EXISTS ${MOCAP_SKIN_SAMPLES} AND MOCAP_PYTHON3)
  add_test(NAME sim_palette.derive COMMAND ${MOCAP_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/derive-skin-palette
           --samples ${MOCAP_SKIN_SAMPLES} --out ${CMAKE_BINARY_DIR}/skin_palette.json)
  set_tests_properties(sim_palette.derive PROPERTIES FIXTURES_SETUP palette)
  add_test(NAME sim_palette.matches_the_shipped_one COMMAND ${CMAKE_COMMAND} -E compare_files
           ${CMAKE_BINARY_DIR}/skin_palette.json ${PROJECT_SOURCE_DIR}/data/sim/skin_palette.json)
  set_tests_properties(sim_palette.matches_the_shipped_one PROPERTIES FIXTURES_REQUIRED palette)
endif()

# The tracker (paper §3) on drawn frames; mocap_eval brings the drawing and the allocation counter.
mocap_test_suite(mocap_tracking_tests tracking SHARDS 3 mocap_eval mocap_sim)
add_test(NAME mocap_cli.skin_eval_scores COMMAND mocap skin-eval --csv ${CMAKE_CURRENT_SOURCE_DIR}/tracking/skin_samples.csv)
set_tests_properties(mocap_cli.skin_eval_scores PROPERTIES PASS_REGULAR_EXPRESSION "\"f1\": 1.0")
add_test(NAME mocap_cli.skin_eval_bad_model_fails COMMAND mocap skin-eval --csv ${CMAKE_CURRENT_SOURCE_DIR}/tracking/skin_samples.csv --model ${CMAKE_CURRENT_SOURCE_DIR}/tracking/skin_samples.csv)
set_tests_properties(mocap_cli.skin_eval_bad_model_fails PROPERTIES PASS_REGULAR_EXPRESSION "not a mocap skin model")
add_test(NAME mocap_cli.track_eval_on_fixture COMMAND mocap track-eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_05_02_excerpt.bvh --frames 8 --threads 1 --json)
set_tests_properties(mocap_cli.track_eval_on_fixture PROPERTIES PASS_REGULAR_EXPRESSION "\"tracker\": \"network\"")
# A folder that is not a take (the happy path: tests/firmware/take_redecode_test.cc).
add_test(NAME mocap_cli.redecode_not_a_take_fails COMMAND mocap redecode ${MOCAP_FIXTURES_DIR})
set_tests_properties(mocap_cli.redecode_not_a_take_fails PROPERTIES PASS_REGULAR_EXPRESSION
                     "take.json: cannot read \\(not a take folder\\?\\)")

# The box: devices (sim backends, failure paths of the real ones) and firmware (config, states,
# LEDs, takes end to end on the sim platform, running the mocapbox binary).
# What the backends share (platform/support: clocks, the frame hand-off queue, debouncing).
mocap_test_suite(mocap_platform_support_tests platform_support mocap_platform_support)
mocap_test_suite(mocap_platform_device_tests platform_devices mocap_sim_camera mocap_libcamera mocap_gpiod mocap_video_file)
# The libgpiod backend the build chose, linked against a fake of that API on a scripted chip.
mocap_test_suite(mocap_gpiod_tests gpiod mocap_gpiod_objects GTest::gmock)
target_sources(mocap_gpiod_tests PRIVATE gpiod/fake_gpiod_state.cc gpiod/fake_gpiod_v${MOCAP_GPIOD_API}.cc)
# opencv_videoio: take_writer_test.cc reads the review video back.
mocap_test_suite(mocap_firmware_tests firmware SHARDS 10 mocap_firmware_sim opencv_videoio)
target_compile_definitions(mocap_firmware_tests PRIVATE MOCAP_BOX_COMMAND="${MOCAP_TARGET_LAUNCHER}$<TARGET_FILE:mocapbox>"
                           MOCAP_CLI_COMMAND="${MOCAP_TARGET_LAUNCHER}$<TARGET_FILE:mocap>"
                           MOCAP_FIRMWARE_DIR="${PROJECT_SOURCE_DIR}/firmware"
                           MOCAP_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(mocap_firmware_tests mocapbox mocap)
target_include_directories(mocap_firmware_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
mocap_test_suite(mocap_box_alloc_tests firmware_alloc SHARDS 4 mocap_firmware_sim mocap_eval)
target_compile_definitions(mocap_box_alloc_tests PRIVATE MOCAP_BOX_COMMAND="${MOCAP_TARGET_LAUNCHER}$<TARGET_FILE:mocapbox>")
target_include_directories(mocap_box_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
# The web server for phones (when built: platform/web): attack tests over plain sockets, the
# password file, sessions, login limits, and `mocap passwd`/`mocap serve` as a script runs them.
if(TARGET mocap_web)
  mocap_test_suite(mocap_web_tests web SHARDS 2 mocap_web PkgConfig::LIBARCHIVE)
  target_compile_definitions(mocap_web_tests PRIVATE MOCAP_CLI_COMMAND="${MOCAP_TARGET_LAUNCHER}$<TARGET_FILE:mocap>")
  add_dependencies(mocap_web_tests mocap)
  # gcc 12 at the sanitizer presets' -O1 reports libstdc++'s own <regex> internals (the page
  # references test) as maybe-uninitialized; the warning stays an error everywhere else.
  target_compile_options(mocap_web_tests PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  # The server inside the box: the first-boot password, why it does not start, and a live sim
  # box in real time driven over HTTP.
  mocap_test_suite(mocap_box_web_tests box_web SHARDS 1 mocap_firmware_sim mocap_web)
  target_compile_definitions(mocap_box_web_tests PRIVATE MOCAP_BOX_COMMAND="${MOCAP_TARGET_LAUNCHER}$<TARGET_FILE:mocapbox>")
  add_dependencies(mocap_box_web_tests mocapbox)
endif()
# The phone pages in headless Chromium, driven by playwright-core (tests/browser): a take the sim
# box recorded under `mocap serve`, and a live sim box's RECORD. They skip (77) without
# /usr/bin/chromium or tests/browser/node_modules (scripts/setup installs both). Natively only:
# node and Chromium are the host's. The screenshots land in the build tree.
find_program(MOCAP_NODE node)
if(TARGET mocap_web AND MOCAP_NODE AND NOT CMAKE_CROSSCOMPILING)
  foreach(part take_page live_box)
    add_test(NAME browser.${part} COMMAND ${MOCAP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/${part}.mjs
             --mocap $<TARGET_FILE:mocap> --mocapbox $<TARGET_FILE:mocapbox>
             --screenshot ${CMAKE_BINARY_DIR}/browser-${part}.png)
    set_tests_properties(browser.${part} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)
  endforeach()
endif()

# `mocap process` on a rendered video: tests/firmware/process_command_test.cc (the tracker, the
# take layout, the frame count, missing and corrupt videos).

# End to end through the decoder twice (without and with the image's depth evidence), with priors.
# Plain regexes: CMake's matcher backtracks badly on alternations over long output.
add_test(NAME mocap_cli.track_eval_with_evidence COMMAND mocap track-eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_05_02_excerpt.bvh --frames 20 --tracker skin --prior ${PROJECT_SOURCE_DIR}/data/prior/cmu_pose_prior.bin --anatomy --json)
set_tests_properties(mocap_cli.track_eval_with_evidence PROPERTIES PASS_REGULAR_EXPRESSION "\"unary_costs\": 2,\n  \"with_evidence\": {\n    \"body\": \"upper\"")
add_test(NAME mocap_cli.track_eval_without_evidence COMMAND mocap track-eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_05_02_excerpt.bvh --frames 20 --tracker skin --json)
set_tests_properties(mocap_cli.track_eval_without_evidence PROPERTIES PASS_REGULAR_EXPRESSION "\"without_evidence\": {\n    \"body\": \"upper\"")
