# Run by cpack (CPACK_PRE_BUILD_SCRIPTS) on the staged files, before the .deb is made:
#  1. files installed to <prefix>/etc move to /etc (install rules say `etc/mocapbox`; Debian keeps
#     configuration in /etc, and the box reads /etc/mocapbox/mocapbox.conf), and each becomes a
#     conffile, so an upgrade never overwrites a config the user edited;
#  2. Depends gains the Debian package of every shared library the staged binaries need
#     (their DT_NEEDED entries, read with readelf, which reads any architecture). The package of
#     a library is looked up in the build machine's dpkg database under its own multiarch
#     directory: Debian names a library's package the same on every architecture, and the
#     sysroot (or multiarch) holds the same Debian release, so this serves cross builds too.
cmake_minimum_required(VERSION 3.25)

set(stage ${CPACK_TEMPORARY_INSTALL_DIRECTORY})
if(NOT IS_DIRECTORY "${stage}")
  message(FATAL_ERROR "DebPrepare: no staging directory '${stage}'")
endif()

# 1. etc
set(prefix_etc "${stage}${CPACK_PACKAGING_INSTALL_PREFIX}/etc")
if(IS_DIRECTORY "${prefix_etc}" AND NOT CPACK_PACKAGING_INSTALL_PREFIX STREQUAL "/")
  file(MAKE_DIRECTORY "${stage}/etc")
  file(GLOB entries RELATIVE "${prefix_etc}" "${prefix_etc}/*")
  foreach(entry IN LISTS entries)
    file(RENAME "${prefix_etc}/${entry}" "${stage}/etc/${entry}")
  endforeach()
  file(REMOVE_RECURSE "${prefix_etc}")
endif()
set(conffiles "")
if(IS_DIRECTORY "${stage}/etc")
  file(GLOB_RECURSE etc_files LIST_DIRECTORIES false RELATIVE "${stage}" "${stage}/etc/*")
  list(SORT etc_files)
  foreach(f IN LISTS etc_files)
    string(APPEND conffiles "/${f}\n")
  endforeach()
endif()
if(conffiles)
  set(conffiles_file "${CPACK_TOPLEVEL_DIRECTORY}/conffiles")
  file(WRITE "${conffiles_file}" "${conffiles}")
  list(APPEND CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${conffiles_file}")
endif()

# 2. Depends
find_program(readelf NAMES readelf REQUIRED)
execute_process(COMMAND dpkg-architecture -qDEB_BUILD_MULTIARCH OUTPUT_VARIABLE build_multiarch
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR NOT build_multiarch)
  execute_process(COMMAND gcc -print-multiarch OUTPUT_VARIABLE build_multiarch
                  OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
endif()
file(GLOB_RECURSE staged LIST_DIRECTORIES false "${stage}/*")
set(sonames "")
foreach(f IN LISTS staged)
  if(IS_SYMLINK "${f}")
    continue()
  endif()
  file(READ "${f}" magic LIMIT 4 HEX)
  if(NOT magic STREQUAL "7f454c46")  # "\x7fELF"
    continue()
  endif()
  execute_process(COMMAND ${readelf} -d "${f}" OUTPUT_VARIABLE dynamic COMMAND_ERROR_IS_FATAL ANY)
  string(REGEX MATCHALL "\\(NEEDED\\)[^[]*\\[[^]]+\\]" needed "${dynamic}")
  foreach(n IN LISTS needed)
    string(REGEX REPLACE ".*\\[([^]]+)\\]" "\\1" soname "${n}")
    list(APPEND sonames "${soname}")
  endforeach()
endforeach()
list(REMOVE_DUPLICATES sonames)
list(SORT sonames)
set(depends "")
foreach(soname IN LISTS sonames)
  execute_process(
    COMMAND dpkg-query -S "/lib/${build_multiarch}/${soname}" "/usr/lib/${build_multiarch}/${soname}"
    OUTPUT_VARIABLE owners ERROR_QUIET)
  string(REGEX MATCHALL "(^|\n)[^:\n]+" names "${owners}")
  set(alternatives "")
  foreach(name IN LISTS names)
    string(STRIP "${name}" name)
    list(APPEND alternatives "${name}")
  endforeach()
  list(REMOVE_DUPLICATES alternatives)
  if(NOT alternatives)
    message(FATAL_ERROR "DebPrepare: no installed package of the build machine holds ${soname} "
                        "(needed by the staged binaries); install it (scripts/setup) or add it "
                        "to CPACK_DEBIAN_PACKAGE_DEPENDS by hand")
  endif()
  list(JOIN alternatives " | " alternative)
  list(APPEND depends "${alternative}")
endforeach()
list(REMOVE_DUPLICATES depends)
foreach(d IN LISTS depends)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", ${d}")
endforeach()
message(STATUS "DebPrepare: Depends: ${CPACK_DEBIAN_PACKAGE_DEPENDS}")
if(conffiles)
  string(REPLACE "\n" " " shown "${conffiles}")
  message(STATUS "DebPrepare: conffiles: ${shown}")
endif()
