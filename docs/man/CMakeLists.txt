# Man pages, one per executable: help2man makes each at build time from the executable's own
# --help and --version, so options never drift from the page, and adds what --help cannot say
# from NAME.h2m here (files, signals, examples, see also). Written to build/man/NAME.SECTION,
# installed under the man directories. Made only where help2man is found (tools/wake.sh
# installs it); help2man runs the executables, so not in a cross build either.
find_program(WAKE_HELP2MAN help2man)
if(NOT WAKE_HELP2MAN)
    message(STATUS "help2man not found: no man pages (Debian's help2man; tools/wake.sh "
                   "installs it)")
    return()
endif()
if(CMAKE_CROSSCOMPILING)
    message(STATUS "cross-compiling: no man pages (help2man runs the executables)")
    return()
endif()
include(GNUInstallDirs)

set(WAKE_MAN_DIR ${PROJECT_BINARY_DIR}/man)
set(_wake_man_pages)

# wake_man_page(<executable> <section> <description>): <description> is the page's NAME line.
function(wake_man_page executable section description)
    set(page ${WAKE_MAN_DIR}/${executable}.${section})
    set(include ${CMAKE_CURRENT_SOURCE_DIR}/${executable}.h2m)
    # --no-info: no pointer to a Texinfo manual, which wake has none of. help2man writes the
    # page only once both options answered, so a failing executable leaves no stale page.
    add_custom_command(OUTPUT ${page}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${WAKE_MAN_DIR}
        COMMAND ${WAKE_HELP2MAN} --no-info --section=${section} --name=${description}
                --include=${include} --output=${page} $<TARGET_FILE:${executable}>
        DEPENDS ${executable} ${include}
        COMMENT "help2man: man/${executable}.${section}"
        VERBATIM)
    # Installed compressed, as Debian policy §12.1 has it (gzip -9n: no name or time in the
    # header, so the same page compresses to the same bytes).
    add_custom_command(OUTPUT ${page}.gz
        COMMAND gzip -9n -c ${page} > ${page}.gz
        DEPENDS ${page}
        VERBATIM)
    install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man${section})
    set(_wake_man_pages ${_wake_man_pages} ${page} ${page}.gz PARENT_SCOPE)
endfunction()

wake_man_page(waked 8 "the wake daemon: live ship state in, ship wakes out")
wake_man_page(wake-tap 1 "subscribe to a wake stream and print what it sends")
wake_man_page(wake-decode 1 "decode NMEA 0183, AIS and NMEA 2000 logs to JSON lines")
wake_man_page(wake-replay 1 "play recorded feeds onto CAN or UDP, record a CAN bus")
wake_man_page(wake-bridge-sim 1 "play a scenario as a bridge simulator's feeds")
wake_man_page(wake-snapshot 1 "run a wake scenario headless and write pictures")
if(TARGET wake-view)
    wake_man_page(wake-view 1 "draw the fleet and its wakes from a wake stream")
endif()

add_custom_target(wake_man_pages ALL DEPENDS ${_wake_man_pages})
