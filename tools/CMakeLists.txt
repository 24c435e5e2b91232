# Host tools: the evaluation library and the `mocap` command.
file(GLOB MOCAP_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/eval/src/*.cc)
add_library(mocap_eval STATIC ${MOCAP_EVAL_SOURCES})
# The allocation counter replaces the global operator new and delete: in a unity build's shared
# translation unit gcc would pair them with other files' allocations (-Wmismatched-new-delete).
set_source_files_properties(eval/src/alloc_counter.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(mocap_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/eval/include)
target_link_libraries(mocap_eval PUBLIC mocap_core mocap_sim nlohmann_json::nlohmann_json ${OpenCV_LIBS} PRIVATE mocap_warnings)
target_compile_definitions(mocap_eval PRIVATE MOCAP_DEFAULT_SKIN_MODEL="${PROJECT_SOURCE_DIR}/data/skin/default.skin")
install(FILES ${PROJECT_SOURCE_DIR}/data/skin/default.skin DESTINATION share/mocapbox/skin)

file(GLOB MOCAP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mocap/*.cc)
add_executable(mocap ${MOCAP_CLI_SOURCES})
# `mocap render` writes videos and pictures: only the tool needs videoio and imgcodecs.
find_package(OpenCV REQUIRED COMPONENTS videoio imgcodecs)
target_link_libraries(mocap PRIVATE mocap_eval mocap_sim mocap_firmware mocap_video_file opencv_videoio opencv_imgcodecs CLI11::CLI11 mocap_warnings)
# `mocap serve` and `mocap passwd` need the web server (platform/web), which a sysroot may lack.
if(TARGET mocap_web)
  target_link_libraries(mocap PRIVATE mocap_web)
  target_compile_definitions(mocap PRIVATE MOCAP_HAVE_WEB=1)
else()
  target_compile_definitions(mocap PRIVATE MOCAP_HAVE_WEB=0)
endif()
install(TARGETS mocap RUNTIME DESTINATION bin)
# `mocap bench` decodes the bundled CMU clip unless told otherwise; installed beside the tool.
install(FILES ${PROJECT_SOURCE_DIR}/tests/fixtures/cmu_05_02.bvh
        DESTINATION share/mocapbox/clips)
target_compile_definitions(mocap PRIVATE MOCAP_VERSION="${PROJECT_VERSION}"
  MOCAP_DEFAULT_CLIP="${PROJECT_SOURCE_DIR}/tests/fixtures/cmu_05_02.bvh")
# The learned pose prior the box loads at start-up (docs/PRIOR.md).
install(FILES ${PROJECT_SOURCE_DIR}/data/prior/cmu_pose_prior.bin DESTINATION share/mocapbox/prior)
