# What the platform's backends share that is not a device: the clocks, the camera thread's frame
# hand-off queue and button debouncing. Interfaces: platform/include/mocap/platform/ (clock.h,
# slot_queue.h, debounce.h). Not in core: the clocks and the queue use the OS (time, blocking
# waits), and debouncing is about buttons, not frames to joints.
add_library(mocap_platform_support STATIC clock.cc slot_queue.cc debounce.cc)
target_include_directories(mocap_platform_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(mocap_platform_support PRIVATE mocap_warnings)
