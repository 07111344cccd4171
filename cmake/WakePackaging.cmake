# Installing and packaging (`cmake --install`, `cpack -G DEB`, `tools/wake.sh package`).
#
# Layout, GNUInstallDirs throughout, relative to the prefix except where a daemon's files must
# be where the system looks:
#   sbin/waked, bin/wake-*                         the daemon and the tools
#   /etc/wake/{waked,vessel-classes}.toml          configuration (conffiles in the package);
#   /etc/wake/modbus/default.toml                  for a prefix other than /usr, PREFIX/etc/wake
#   /lib/systemd/system/waked.service              the unit (PREFIX/lib/systemd/system likewise)
#   share/wake/proto/wake/v1/*.proto               the stream's and ShipState's schemas
#   share/wake/scenarios/*.toml                    scenarios for wake-bridge-sim and wake-snapshot
#   share/doc/wake/                                README, docs, examples (demo and paper modes)
#   share/man/man{1,8}/                            man pages (where help2man made them)
#   include/wake/, lib/libwake_{client,proto}.a,   the stream client library, for a render host:
#   lib/cmake/wake/                                find_package(wake) → wake::client
# The /etc and unit directories are decided at install time from the prefix then in force, so
# one build tree installs to /usr/local, to a temporary prefix or (through cpack) to /usr alike.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Where /etc and the systemd units go for the prefix `cmake --install` (or cpack) uses, without
# their leading '/': the destinations below start with one, so that CMake takes them as
# absolute (DESTDIR still applies) and does not put the prefix in front again.
install(CODE [[
    if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
        set(WAKE_ETC_DIR "etc")
        set(WAKE_UNIT_DIR "lib/systemd/system")
    else()
        string(REGEX REPLACE "^/+" "" _wake_prefix "${CMAKE_INSTALL_PREFIX}")
        set(WAKE_ETC_DIR "${_wake_prefix}/etc")
        set(WAKE_UNIT_DIR "${_wake_prefix}/lib/systemd/system")
    endif()
]] COMPONENT wake)

set(_wake_programs wake-tap wake-decode wake-replay wake-bridge-sim wake-snapshot)
if(TARGET wake-view)
    list(APPEND _wake_programs wake-view)
endif()
install(TARGETS waked RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR} COMPONENT wake)
install(TARGETS ${_wake_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT wake)

install(FILES config/waked.toml config/vessel-classes.toml
        DESTINATION "/\${WAKE_ETC_DIR}/wake" COMPONENT wake)
install(FILES config/modbus/default.toml DESTINATION "/\${WAKE_ETC_DIR}/wake/modbus" COMPONENT wake)
install(FILES packaging/systemd/waked.service DESTINATION "/\${WAKE_UNIT_DIR}" COMPONENT wake)

install(DIRECTORY proto/wake DESTINATION ${CMAKE_INSTALL_DATADIR}/wake/proto COMPONENT wake
        FILES_MATCHING PATTERN "*.proto")
install(DIRECTORY config/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wake/scenarios
        COMPONENT wake FILES_MATCHING PATTERN "*.toml")
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT wake)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT wake
        FILES_MATCHING PATTERN "*.md")
install(FILES config/demo.toml config/paper-mode.toml
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT wake)

# The client library and what its headers include: wake::client (framing, frames, births, the
# live set), its generated protobuf messages (wake::proto) and wake::common's varints.
set_target_properties(wake_client PROPERTIES EXPORT_NAME client)
set_target_properties(wake_proto PROPERTIES EXPORT_NAME proto)
set_target_properties(wake_common PROPERTIES EXPORT_NAME common)
install(TARGETS wake_client wake_proto wake_common EXPORT wake-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT wake
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wake)
install(FILES src/stream/wire.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wake/stream
        COMPONENT wake)
install(DIRECTORY src/stream/client/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wake/stream/client
        COMPONENT wake FILES_MATCHING PATTERN "*.hpp")
install(FILES src/common/varint.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wake/common
        COMPONENT wake)
install(DIRECTORY ${PROJECT_BINARY_DIR}/src/stream/proto/wake
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wake COMPONENT wake
        FILES_MATCHING PATTERN "*.pb.h")
set(_wake_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/wake)
install(EXPORT wake-targets NAMESPACE wake:: DESTINATION ${_wake_cmake_dir} COMPONENT wake)
configure_package_config_file(cmake/wake-config.cmake.in
                              ${PROJECT_BINARY_DIR}/wake-config.cmake
                              INSTALL_DESTINATION ${_wake_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wake-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wake-config.cmake ${PROJECT_BINARY_DIR}/wake-config-version.cmake
        DESTINATION ${_wake_cmake_dir} COMPONENT wake)

# The Debian package: one package, wake, of everything above.
set(_wake_deb ${PROJECT_BINARY_DIR}/packaging/debian)
file(MAKE_DIRECTORY ${_wake_deb})
configure_file(packaging/debian/changelog.in ${_wake_deb}/changelog @ONLY)
# Debian policy §12.7: the changelog, compressed with gzip -9n (no name or time in the header,
# so the package builds the same twice); a native package's is changelog.gz.
add_custom_command(OUTPUT ${_wake_deb}/changelog.gz
                   COMMAND gzip -9n -c ${_wake_deb}/changelog > ${_wake_deb}/changelog.gz
                   DEPENDS ${_wake_deb}/changelog VERBATIM)
add_custom_target(wake_deb_changelog ALL DEPENDS ${_wake_deb}/changelog.gz)
install(FILES packaging/debian/copyright ${_wake_deb}/changelog.gz
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT wake)
# Every file under /etc is the administrator's once installed: a conffile, kept on upgrade.
file(WRITE ${_wake_deb}/conffiles
     "/etc/wake/waked.toml\n/etc/wake/vessel-classes.toml\n/etc/wake/modbus/default.toml\n")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME wake)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "wake developers <maintainers@wake.example.org>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION net)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://wake.invalid/")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "ship-wake server for ship simulators")
# The extended description: CPack puts the summary first and a space before every line (an
# empty one becomes the paragraph separator " .").
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "waked takes live ship state from a bridge simulator's feeds (NMEA 0183 and
AIS over UDP, NMEA 2000 over SocketCAN, Modbus registers of a bridge
gateway), tracks every vessel, runs the particle emitters of Kelvin ship
waves, bow spray and stern wash for each, and streams the particle buffers
to render clients as protobuf over TCP.

The package holds the daemon with its systemd unit, the tools (wake-tap,
wake-decode, wake-replay, wake-bridge-sim, wake-snapshot, wake-view), the
stream schemas and the stream client library.")
# Depends from the shared libraries the executables link (dpkg-shlibdeps), and the helpers the
# maintainer scripts call.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "init-system-helpers (>= 1.54~)")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    "${_wake_deb}/conffiles;${PROJECT_SOURCE_DIR}/packaging/debian/postinst;${PROJECT_SOURCE_DIR}/packaging/debian/prerm;${PROJECT_SOURCE_DIR}/packaging/debian/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
