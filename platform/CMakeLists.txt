# platform: the outside world behind small interfaces, a real and a simulated backend each.
# The simulation backend (a rendered dancer) is built everywhere, for tests and the host tools.
# The device backends (camera, GPIO, clock) join here, each with its own add_subdirectory line.
add_subdirectory(sim)
