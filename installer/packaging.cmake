# The Debian package (issue #19, docs/packaging.md): what `cpack` in a configured build tree puts
# into <build>/package/hybridarm_<version>_<arch>.deb. Included from the top-level CMakeLists.txt
# when both executables are built. installer/check-package.sh builds the package, installs it into
# a scratch root and checks it.
include(GNUInstallDirs)

set(_pkg_source ${PROJECT_SOURCE_DIR}/installer)
set(_pkg_binary ${PROJECT_BINARY_DIR}/package-files)
set(_pkg_doc ${CMAKE_INSTALL_DATAROOTDIR}/doc/hybridarm)

function(hybridarm_require_program var program debian_package)
  find_program(${var} ${program})
  if(NOT ${var})
    message(FATAL_ERROR "${program} is needed to build the Debian package (Debian package "
                        "${debian_package}; installer/setup.sh installs it), or configure with "
                        "-DHYBRIDARM_PACKAGE=OFF")
  endif()
endfunction()
hybridarm_require_program(HYBRIDARM_HELP2MAN help2man help2man)
hybridarm_require_program(HYBRIDARM_GZIP gzip gzip)
hybridarm_require_program(HYBRIDARM_DPKG_PARSECHANGELOG dpkg-parsechangelog dpkg-dev)

# One source for the release: the latest entry of installer/debian/changelog names the version,
# which must be the project's, and its date dates the AppStream release and the man pages.
set(_changelog ${_pkg_source}/debian/changelog)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_changelog})
foreach(field Version Timestamp)
  execute_process(COMMAND ${HYBRIDARM_DPKG_PARSECHANGELOG} -l ${_changelog} -S ${field}
                  OUTPUT_VARIABLE _changelog_${field} OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _rc ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "installer/debian/changelog cannot be read: ${_err}")
  endif()
endforeach()
if(NOT _changelog_Version STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "installer/debian/changelog's latest entry is version ${_changelog_Version}, "
                      "the project's is ${PROJECT_VERSION} (CMakeLists.txt): add an entry for "
                      "${PROJECT_VERSION} (dch -v ${PROJECT_VERSION})")
endif()
set(HYBRIDARM_RELEASE_EPOCH ${_changelog_Timestamp})
# string(TIMESTAMP) formats SOURCE_DATE_EPOCH when it is set: the changelog's date, as a date.
set(_saved_epoch "$ENV{SOURCE_DATE_EPOCH}")
set(ENV{SOURCE_DATE_EPOCH} ${HYBRIDARM_RELEASE_EPOCH})
string(TIMESTAMP HYBRIDARM_RELEASE_DATE "%Y-%m-%d" UTC)
if(_saved_epoch STREQUAL "")
  unset(ENV{SOURCE_DATE_EPOCH})
else()
  set(ENV{SOURCE_DATE_EPOCH} "${_saved_epoch}")
endif()

# The real device's set-up (examples): the .network file takes can0's name and bit rate from the
# default profile, so the two cannot disagree.
set(_profile ${PROJECT_SOURCE_DIR}/resources/profiles/paper-j2.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_profile})
file(READ ${_profile} _profile_json)
string(JSON HYBRIDARM_CAN_INTERFACE GET "${_profile_json}" can interface)
string(JSON HYBRIDARM_CAN_BITRATE GET "${_profile_json}" can bitrate_bit_s)
configure_file(${_pkg_source}/examples/can0.network.in ${_pkg_binary}/examples/can0.network @ONLY)
configure_file(${PROJECT_SOURCE_DIR}/resources/hybridarm.metainfo.xml.in
               ${_pkg_binary}/${HYBRIDARM_APP_ID}.metainfo.xml @ONLY)

# Man pages from the programs' own --help and --version (help2man), gzipped as Debian wants them
# (-9, no name or time stamp in the header). hybridarm-cli's page has each command's --help too.
set(_cli_commands reproduce sweep run balance sessions:list sessions:show sessions:export
                  sessions:progress sessions:report sessions:plot can:load
                  can:decode identify calibrate)
set(_man_pages)
foreach(program hybridarm hybridarm-cli)
  set(_page ${_pkg_binary}/man/${program}.1.gz)
  if(program STREQUAL "hybridarm")
    set(_what "therapy sessions on the hybrid arm exoskeleton")
    set(_commands "")
  else()
    set(_what "the hybrid arm exoskeleton's command line: the paper's figures, sessions, the CAN bus")
    set(_commands "${_cli_commands}")
  endif()
  add_custom_command(OUTPUT ${_page}
    COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${HYBRIDARM_HELP2MAN} -DGZIP=${HYBRIDARM_GZIP}
            -DPROGRAM=$<TARGET_FILE:${program}> -DNAME=${program} "-DWHAT=${_what}"
            "-DCOMMANDS=${_commands}" -DEPOCH=${HYBRIDARM_RELEASE_EPOCH} -DOUTPUT=${_page}
            -P ${_pkg_source}/man_page.cmake
    DEPENDS ${program} ${_pkg_source}/man_page.cmake ${_changelog}
    COMMENT "Writing the man page of ${program}"
    VERBATIM)
  list(APPEND _man_pages ${_page})
endforeach()
add_custom_target(hybridarm_man_pages ALL DEPENDS ${_man_pages})

# The changelog, gzipped like the man pages.
add_custom_command(OUTPUT ${_pkg_binary}/changelog.gz
  COMMAND ${CMAKE_COMMAND} -DGZIP=${HYBRIDARM_GZIP} -DINPUT=${_changelog}
          -DOUTPUT=${_pkg_binary}/changelog.gz -P ${_pkg_source}/gzip.cmake
  DEPENDS ${_changelog} ${_pkg_source}/gzip.cmake
  VERBATIM)
add_custom_target(hybridarm_package_changelog ALL DEPENDS ${_pkg_binary}/changelog.gz)

# Contents.
install(FILES ${_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/resources/profiles/paper-j2.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hybridarm/profiles)
install(FILES ${PROJECT_SOURCE_DIR}/resources/can/hybridarm.dbc
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hybridarm/can)
install(FILES ${PROJECT_SOURCE_DIR}/resources/hybridarm.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications RENAME ${HYBRIDARM_APP_ID}.desktop)
install(FILES ${_pkg_binary}/${HYBRIDARM_APP_ID}.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/hybridarm.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
foreach(size ${HYBRIDARM_ICON_SIZES})
  install(FILES ${HYBRIDARM_ICON_DIR}/hicolor/${size}x${size}/apps/hybridarm.png
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps)
endforeach()
install(FILES ${_pkg_source}/debian/copyright ${_pkg_binary}/changelog.gz DESTINATION ${_pkg_doc})
install(FILES ${_pkg_binary}/examples/can0.network
              ${_pkg_source}/examples/hybridarm-realtime.conf
              ${_pkg_source}/examples/70-hybridarm-can-adapter.rules
              ${_pkg_source}/examples/README
        DESTINATION ${_pkg_doc}/examples)
# The documentation, with the links between its pages intact.
install(FILES
  ${PROJECT_SOURCE_DIR}/docs/clinician-quick-start.md
  ${PROJECT_SOURCE_DIR}/docs/researcher-guide.md
  ${PROJECT_SOURCE_DIR}/docs/engineer-guide.md
  ${PROJECT_SOURCE_DIR}/docs/packaging.md
  ${PROJECT_SOURCE_DIR}/docs/architecture.md
  ${PROJECT_SOURCE_DIR}/docs/can-protocol.md
  ${PROJECT_SOURCE_DIR}/docs/control.md
  ${PROJECT_SOURCE_DIR}/docs/model.md
  ${PROJECT_SOURCE_DIR}/docs/performance.md
  ${PROJECT_SOURCE_DIR}/docs/realtime.md
  ${PROJECT_SOURCE_DIR}/docs/safety.md
  ${PROJECT_SOURCE_DIR}/docs/simulation.md
  ${PROJECT_SOURCE_DIR}/docs/storage.md
  ${PROJECT_SOURCE_DIR}/docs/ui.md
  DESTINATION ${_pkg_doc})
set(_doc_images_manifest ${PROJECT_SOURCE_DIR}/docs/images/manifest.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_doc_images_manifest})
file(STRINGS ${_doc_images_manifest} _doc_images REGEX "^[^#].*\\.png")
list(TRANSFORM _doc_images REPLACE "^([^ \t]+).*" "${PROJECT_SOURCE_DIR}/docs/images/\\1")
install(FILES ${_doc_images} DESTINATION ${_pkg_doc}/images)

# The package.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hybridarm)
set(CPACK_PACKAGE_VENDOR "HybridArm maintainers")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
# Directories 0755 whatever the umask of whoever builds the package.
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(HYBRIDARM_PACKAGE_MAINTAINER
    "HybridArm maintainers <maintainers@users.noreply.hybridarm.example>"
    CACHE STRING "The Debian package's Maintainer field")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${HYBRIDARM_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "therapist's application for a hybrid arm exoskeleton")
file(READ ${_pkg_source}/debian/description CPACK_DEBIAN_PACKAGE_DESCRIPTION)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_pkg_source}/debian/description)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Depends from dpkg-shlibdeps: every library the executables link. The Qt plugins loaded at run
# time (the platforms xcb and offscreen) are in libqt6gui6, which the executables link anyway;
# installer/check-package.sh proves that every library the programs load is pulled in.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
set(CPACK_SOURCE_IGNORE_FILES "/build/" "/\\\\.git/")
include(CPack)
