# core: pure algorithms. Fixed memory in the frame loop; Eigen, and XNNPACK for the pose network
# (keypoints/); no OS calls.
file(GLOB_RECURSE MOCAP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(mocap_core STATIC ${MOCAP_CORE_SOURCES})
target_include_directories(mocap_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mocap_core PUBLIC Eigen3::Eigen PRIVATE XNNPACK::XNNPACK mocap_warnings)
target_include_directories(mocap_core SYSTEM PRIVATE ${FLATBUFFERS_INCLUDE_DIR})

# Unity builds (CMakePresets.json) leave each of the decoder's files (flip_decoder*.cc) in a
# translation unit of its own, so that its hot loops compile the same in every preset.
file(GLOB MOCAP_DECODER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/flip_decoder*.cc)
set_source_files_properties(${MOCAP_DECODER_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
