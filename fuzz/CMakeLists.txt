# libFuzzer targets, one per parser of outside input (preset `fuzz`: clang, ASan + UBSan).
# Every target is declared here, with its seeds (globs; tests/fixtures and fuzz/seeds/<name>/),
# dictionary and maximum input length; configure writes them to fuzz-targets.tsv, which
# scripts/fuzz reads, so a target added here is built, smoke-run in CI and long-run by hand with
# no other change. A crash found becomes a regression test in the normal suites (tests/), with the
# input under tests/fixtures/fuzz/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (cmake --preset fuzz)")
endif()

add_custom_target(mocap_fuzzers)
set(MOCAP_FUZZ_TARGET_LINES "")

# mocap_fuzz_target(NAME SOURCES file.cc... LIBS lib... SEEDS glob... [DICT file] [MAX_LEN n])
function(mocap_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "DICT;MAX_LEN" "SOURCES;LIBS;SEEDS")
  set(target ${name}_fuzz)
  add_executable(${target} ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE ${arg_LIBS} mocap_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(mocap_fuzzers ${target})
  file(GLOB seeds CONFIGURE_DEPENDS ${arg_SEEDS})
  if(NOT seeds)
    message(FATAL_ERROR "fuzz target ${name}: no seed matches ${arg_SEEDS}")
  endif()
  if(arg_DICT)
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dicts/${arg_DICT})
  else()
    set(dict "-")
  endif()
  if(NOT arg_MAX_LEN)
    set(arg_MAX_LEN 65536)
  endif()
  list(JOIN seeds ":" seed_list)
  # name, binary, max_len, dictionary (- for none), seed files separated by ':'
  set(MOCAP_FUZZ_TARGET_LINES
      "${MOCAP_FUZZ_TARGET_LINES}${name}\t$<TARGET_FILE:${target}>\t${arg_MAX_LEN}\t${dict}\t${seed_list}\n"
      PARENT_SCOPE)
endfunction()

set(fixtures ${PROJECT_SOURCE_DIR}/tests/fixtures)
set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds)

# BVH clips (mocap eval/bench/render --bvh, scenario "bvh"): the parser, then what the box does
# with a clip that parsed (skeleton mapping, forward kinematics).
mocap_fuzz_target(bvh SOURCES bvh_fuzz.cc LIBS mocap_core
                  SEEDS ${fixtures}/*.bvh ${seeds}/bvh/* DICT bvh.dict MAX_LEN 16384)

# Skeleton map files (mocap eval --map): JSON names applied to the CMU 131_01 skeleton.
mocap_fuzz_target(skeleton_map SOURCES skeleton_map_fuzz.cc
                  LIBS mocap_core nlohmann_json::nlohmann_json
                  SEEDS ${seeds}/skeleton_map/* DICT skeleton_map.dict MAX_LEN 4096)
target_compile_definitions(skeleton_map_fuzz PRIVATE
                           MOCAP_FUZZ_CLIP="${fixtures}/cmu_131_01_excerpt.bvh")

# Pose prior files (share/mocapbox/prior/*.bin, mocap eval --prior): parse, round trip, cost.
mocap_fuzz_target(pose_prior SOURCES pose_prior_fuzz.cc LIBS mocap_core
                  SEEDS ${PROJECT_SOURCE_DIR}/data/prior/*.bin ${seeds}/pose_prior/* MAX_LEN 65536)

# Skin samples (mocap skin-eval --csv, skin-train) and skin model files (--model), by first byte.
mocap_fuzz_target(skin SOURCES skin_fuzz.cc LIBS mocap_core
                  SEEDS ${seeds}/skin_samples/* MAX_LEN 16384)

# Parsers still to come (issues 4 and 5) are added the same way, e.g.
#   mocap_fuzz_target(config SOURCES config_fuzz.cc LIBS mocap_firmware SEEDS ${seeds}/config/*)

file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz-targets.tsv CONTENT "${MOCAP_FUZZ_TARGET_LINES}")
