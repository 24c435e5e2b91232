# mocap_web: the web server that lets a phone look at and download takes (libmicrohttpd), with
# its password file, sessions and login limits (libsodium) and a take's zip (libarchive).
# Optional: a sysroot without the three libraries builds everything else, and `mocap serve`/`mocap
# passwd` then say what is missing. libarchive is global: the tests read the zips back with it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MICROHTTPD IMPORTED_TARGET libmicrohttpd)
pkg_check_modules(SODIUM IMPORTED_TARGET libsodium)
pkg_check_modules(LIBARCHIVE IMPORTED_TARGET GLOBAL libarchive)
if(NOT MICROHTTPD_FOUND OR NOT SODIUM_FOUND OR NOT LIBARCHIVE_FOUND)
  message(WARNING "web server not built: libmicrohttpd-dev, libsodium-dev and libarchive-dev are "
                  "needed (scripts/setup installs them; for a cross build, scripts/make-sysroot "
                  "again)")
  return()
endif()
message(STATUS "web server: libmicrohttpd ${MICROHTTPD_VERSION}, libsodium ${SODIUM_VERSION}, "
               "libarchive ${LIBARCHIVE_VERSION}")
file(GLOB MOCAP_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(mocap_web STATIC ${MOCAP_WEB_SOURCES})
target_include_directories(mocap_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mocap_web PUBLIC mocap_core nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::MICROHTTPD PkgConfig::SODIUM PkgConfig::LIBARCHIVE
                              mocap_warnings)
# The pages ship in the package; a build run from the tree finds them in the source.
target_compile_definitions(mocap_web PRIVATE MOCAP_SOURCE_WEB_DIR="${PROJECT_SOURCE_DIR}/data/web")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/web/ DESTINATION share/mocapbox/web)
