# platform: the box's outside world behind small interfaces (camera, GPIO, clock).
add_subdirectory(devices)
