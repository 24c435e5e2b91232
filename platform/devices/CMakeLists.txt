# The box's devices: camera (libcamera, video file, simulated), GPIO (libgpiod, simulated).
# Interfaces: platform/include/mocap/platform/*.h (namespace mocap::platform).
set(MOCAP_PLATFORM_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../include)

# The interfaces' names and the simulated buttons, on the clocks, queue and debouncer of support/.
add_library(mocap_platform STATIC names.cc sim_gpio.cc)
target_include_directories(mocap_platform PUBLIC ${MOCAP_PLATFORM_INCLUDE})
target_link_libraries(mocap_platform PUBLIC mocap_core mocap_platform_support PRIVATE mocap_warnings)

# The simulated dancer and camera (host simulation: the renderer of platform/sim films it).
add_library(mocap_sim_camera STATIC dancer_motion.cc scenario_camera.cc)
target_link_libraries(mocap_sim_camera PUBLIC mocap_platform mocap_sim opencv_core PRIVATE
                      mocap_warnings)
target_include_directories(mocap_sim_camera SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# A video file as a camera (OpenCV videoio).
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
add_library(mocap_video_file STATIC video_file_camera.cc)
target_link_libraries(mocap_video_file PUBLIC mocap_platform PRIVATE opencv_core opencv_videoio
                      mocap_warnings)
target_include_directories(mocap_video_file SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The real backends, built and linked on every Linux build so that they never rot.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBCAMERA REQUIRED IMPORTED_TARGET libcamera)
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod)

add_library(mocap_libcamera STATIC libcamera_camera.cc)
target_link_libraries(mocap_libcamera PUBLIC mocap_platform PRIVATE PkgConfig::LIBCAMERA
                      mocap_warnings)
# libcamera's headers are not -Wshadow/-Wconversion clean: include them as system headers.
target_include_directories(mocap_libcamera SYSTEM PRIVATE ${LIBCAMERA_INCLUDE_DIRS})

# libgpiod's 2.x API (Debian 13) replaced the 1.6 one (Debian 12): one backend for each. Its
# objects are linked against the real library here and against a fake one in tests/gpiod.
string(REGEX MATCH "^[0-9]+" MOCAP_GPIOD_API ${LIBGPIOD_VERSION})
set(MOCAP_GPIOD_API ${MOCAP_GPIOD_API} CACHE INTERNAL "libgpiod's major version: the backend built")
if(MOCAP_GPIOD_API GREATER_EQUAL 2)
  set(gpiod_backend gpiod_gpio_v2.cc)
else()
  set(gpiod_backend gpiod_gpio_v1.cc)
endif()
message(STATUS "GPIO: libgpiod ${LIBGPIOD_VERSION}, ${gpiod_backend}")
add_library(mocap_gpiod_objects OBJECT ${gpiod_backend} gpiod_common.cc)
target_link_libraries(mocap_gpiod_objects PUBLIC mocap_platform PRIVATE mocap_warnings)
target_include_directories(mocap_gpiod_objects SYSTEM PUBLIC ${LIBGPIOD_INCLUDE_DIRS})
add_library(mocap_gpiod STATIC $<TARGET_OBJECTS:mocap_gpiod_objects>)
target_link_libraries(mocap_gpiod PUBLIC mocap_platform PRIVATE PkgConfig::LIBGPIOD)
