# Google Benchmark suites for finer work beside `mocap bench`.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
add_executable(mocap_benchmarks ${sources})
target_link_libraries(mocap_benchmarks PRIVATE mocap_eval mocap_sim benchmark::benchmark benchmark::benchmark_main mocap_warnings)
target_compile_definitions(mocap_benchmarks PRIVATE
  MOCAP_BENCH_CLIP="${PROJECT_SOURCE_DIR}/tests/fixtures/cmu_05_02.bvh"
  MOCAP_PRIOR_FILE="${PROJECT_SOURCE_DIR}/data/prior/cmu_pose_prior.bin")
