# wake_target_defaults(<target>): C++20, the house warning set, optional -Werror and sanitizers
# (WAKE_SANITIZE; WAKE_BUILD_FUZZ adds libFuzzer's coverage instrumentation).
# Applied per target (no global flags), so third-party code is never built with them.
function(wake_target_defaults target)
    target_compile_features(${target} PUBLIC cxx_std_20)
    set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow)
    # GCC 12 reports impossible memcpy overlaps inside std::string's operator+ at -O3 (GCC bug
    # 105651); the warning is noise there.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
        target_compile_options(${target} PRIVATE -Wno-restrict)
    endif()
    if(WAKE_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
    # -fno-sanitize-recover: a UBSan finding aborts the test that reached it instead of
    # printing a line that a passing suite hides.
    if(WAKE_SANITIZE OR WAKE_BUILD_FUZZ)
        target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                               -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
        target_link_options(${target} PRIVATE -fsanitize=address,undefined
                            -fno-sanitize-recover=undefined)
    endif()
    # The fuzz preset: every library a fuzz target links gets libFuzzer's coverage
    # instrumentation too, so the fuzzer is guided by the code under test, not only by the
    # target's own few lines. The targets themselves add -fsanitize=fuzzer (tests/fuzz).
    if(WAKE_BUILD_FUZZ)
        target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
endfunction()
