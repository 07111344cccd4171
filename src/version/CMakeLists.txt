# wake::version: the project's version and the source tree's `git describe` (version.hpp), for
# every executable's --version. The describe is taken at every build, not only at configure
# time: a target that always runs git_describe.cmake, which rewrites git_describe.cpp only when
# the text changes. Ninja then restats the file (a byproduct) and rebuilds nothing when it is
# the same; a commit recompiles that one file and relinks the executables, whose --version and
# man pages then name it. Pure: the standard library alone.
find_package(Git QUIET)

set(_wake_git_describe_cpp ${CMAKE_CURRENT_BINARY_DIR}/git_describe.cpp)
add_custom_target(wake_version_git_describe
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DOUTPUT=${_wake_git_describe_cpp} "-DGIT=${GIT_EXECUTABLE}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/git_describe.cmake
    BYPRODUCTS ${_wake_git_describe_cpp}
    COMMENT "git describe of ${PROJECT_SOURCE_DIR}"
    VERBATIM)

add_library(wake_version version.cpp ${_wake_git_describe_cpp})
add_library(wake::version ALIAS wake_version)
wake_module_include_root(wake_version version)
add_dependencies(wake_version wake_version_git_describe)
target_compile_definitions(wake_version PRIVATE WAKE_PROJECT_VERSION="${PROJECT_VERSION}")
wake_target_defaults(wake_version)
