# firmware: the box. mocap_firmware (state machine, LEDs, config, takes, recovery, the frame
# loop), mocap_firmware_sim (the simulated platform), and the mocapbox executable.
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
find_package(OpenSSL REQUIRED)  # SHA-256 of the pose networks' files
file(GLOB MOCAP_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
list(FILTER MOCAP_FIRMWARE_SOURCES EXCLUDE REGEX "(sim_box|box_web)\\.cc$")
add_library(mocap_firmware STATIC ${MOCAP_FIRMWARE_SOURCES})
target_include_directories(mocap_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mocap_firmware PUBLIC mocap_core mocap_platform nlohmann_json::nlohmann_json
                      opencv_core PRIVATE opencv_imgproc opencv_videoio OpenSSL::Crypto mocap_warnings)
target_include_directories(mocap_firmware SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(mocap_firmware PRIVATE MOCAP_VERSION="${PROJECT_VERSION}"
                           MOCAP_INSTALL_DATA_DIR="${CMAKE_INSTALL_PREFIX}/share/mocapbox"
                           MOCAP_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The web server inside the box, with platform/web when that is built (else the box logs that it
# has none and records as ever).
add_library(mocap_box_web STATIC src/box_web.cc)
target_link_libraries(mocap_box_web PUBLIC mocap_firmware PRIVATE mocap_warnings)
if(TARGET mocap_web)
  target_link_libraries(mocap_box_web PRIVATE mocap_web)
  target_compile_definitions(mocap_box_web PRIVATE MOCAP_BOX_WEB=1)
endif()

add_library(mocap_firmware_sim STATIC src/sim_box.cc)
target_link_libraries(mocap_firmware_sim PUBLIC mocap_firmware mocap_box_web mocap_sim_camera
                      PRIVATE mocap_warnings)

add_executable(mocapbox main.cc)
target_link_libraries(mocapbox PRIVATE mocap_firmware_sim mocap_libcamera mocap_gpiod CLI11::CLI11
                      mocap_warnings)

# The package layout (issue 6 packages exactly this): the binary, the unit, the default config.
install(TARGETS mocapbox RUNTIME DESTINATION bin)
install(FILES mocapbox.service DESTINATION lib/systemd/system)
install(FILES mocapbox.conf DESTINATION etc/mocapbox)
install(FILES ${PROJECT_SOURCE_DIR}/data/skin/default.skin DESTINATION share/mocapbox/skin)
install(FILES ${PROJECT_SOURCE_DIR}/data/prior/cmu_pose_prior.bin DESTINATION share/mocapbox/prior)
# The pose networks, their checksums, licence and provenance (data/models/SOURCE.md).
install(FILES ${PROJECT_SOURCE_DIR}/data/models/pose_detection.tflite
        ${PROJECT_SOURCE_DIR}/data/models/pose_landmark_lite.tflite
        ${PROJECT_SOURCE_DIR}/data/models/pose_landmark_full.tflite
        ${PROJECT_SOURCE_DIR}/data/models/SHA256SUMS ${PROJECT_SOURCE_DIR}/data/models/LICENSE
        ${PROJECT_SOURCE_DIR}/data/models/SOURCE.md DESTINATION share/mocapbox/models)
