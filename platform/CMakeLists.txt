# platform: the outside world behind small interfaces, a real and a simulated backend each.
# The simulation backend (a rendered dancer) is built everywhere, for tests and the host tools.
# support: clocks, the frame hand-off queue and debouncing, shared by the backends; devices: the
# camera and GPIO backends; web: the web server for phones (optional, see web/CMakeLists.txt).
add_subdirectory(sim)
add_subdirectory(support)
add_subdirectory(devices)
add_subdirectory(web)
