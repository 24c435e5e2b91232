# GoogleTest suites, one binary per area, each test registered with CTest.
include(GoogleTest)
set(MOCAP_FIXTURES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
# Real motion capture beside the checkout; tests that need it skip when it is absent.
get_filename_component(MOCAP_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)

function(mocap_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main mocap_warnings)
  target_compile_definitions(${name} PRIVATE MOCAP_FIXTURES_DIR="${MOCAP_FIXTURES_DIR}"
                                             MOCAP_SHARED_DATA_DIR="${MOCAP_SHARED_DATA_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

mocap_test_suite(mocap_core_tests core mocap_core)
mocap_test_suite(mocap_eval_tests eval mocap_eval)
target_include_directories(mocap_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_include_directories(mocap_eval_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)

# The command line: clear failures, and the install layout.
add_test(NAME mocap_cli.missing_file_fails COMMAND mocap eval --bvh ${CMAKE_BINARY_DIR}/no-such.bvh)
set_tests_properties(mocap_cli.missing_file_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME mocap_cli.eval_on_fixture COMMAND mocap eval --bvh ${MOCAP_FIXTURES_DIR}/cmu_131_01_excerpt.bvh --body full --json)
set_tests_properties(mocap_cli.eval_on_fixture PROPERTIES PASS_REGULAR_EXPRESSION "\"flip_accuracy\"")
add_test(NAME mocap_cli.install COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${CMAKE_BINARY_DIR}/test-install)
add_test(NAME mocap_cli.installed_binary_runs COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} ${CMAKE_BINARY_DIR}/test-install/bin/mocap bench --repeats 1 --exhaustive-frames 2)
set_tests_properties(mocap_cli.install PROPERTIES FIXTURES_SETUP installed)
set_tests_properties(mocap_cli.installed_binary_runs PROPERTIES FIXTURES_REQUIRED installed PASS_REGULAR_EXPRESSION "allocations_per_frame")
