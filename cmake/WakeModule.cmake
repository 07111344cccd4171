# wake_module_include_root(<target> <module>): the include root of src/<module> for <target>
# and everything that links it. The root is a directory in the build tree holding one symlink,
# <module> -> src/<module>, so the spelling stays `#include "<module>/x.hpp"` while a target
# finds only the headers of itself and of the modules it links (the whole of src/ as an
# include directory let anything include anything). Installed, the client library's headers
# are under include/wake instead (cmake/WakePackaging.cmake).
function(wake_module_include_root target module)
    set(root ${PROJECT_BINARY_DIR}/include/${module})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${module} ${root}/${module} SYMBOLIC)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
        target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${root}>)
    else()
        target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>)
    endif()
endfunction()
