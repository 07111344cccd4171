# wake::web: the web port (http://HOST:PORT): the viewer page built into waked, the births stream
# over WebSocket through the stream server's connections, and the JSON API.
find_package(nlohmann_json REQUIRED)

# websocketpp 0.8.2 (header-only, Debian's libwebsocketpp-dev) does not compile as C++20: the
# one file that includes it is a library of its own, built as C++17 (ws_engine.hpp).
find_path(WAKE_WEBSOCKETPP_INCLUDE websocketpp/server.hpp REQUIRED)
add_library(wake_ws_engine STATIC ws_engine.cpp ws_client_engine.cpp)
wake_module_include_root(wake_ws_engine web)
target_include_directories(wake_ws_engine SYSTEM PRIVATE ${WAKE_WEBSOCKETPP_INCLUDE})
set_target_properties(wake_ws_engine PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                      CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
target_compile_options(wake_ws_engine PRIVATE -Wall -Wextra)
# The sanitizers and the fuzzers' coverage reach into it as into every other library
# (cmake/WakeWarnings.cmake): it parses what any peer sends.
if(WAKE_SANITIZE OR WAKE_BUILD_FUZZ)
    target_compile_options(wake_ws_engine PRIVATE -fsanitize=address,undefined
                           -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(wake_ws_engine PUBLIC -fsanitize=address,undefined)
endif()
if(WAKE_BUILD_FUZZ)
    target_compile_options(wake_ws_engine PRIVATE -fsanitize=fuzzer-no-link)
endif()

# The page's files (web/dist, committed; rebuilt from web/src by web/build.mjs where npm is
# present) as a C++ source, remade when one of them changes.
set(wake_web_dist ${PROJECT_SOURCE_DIR}/web/dist)
file(GLOB_RECURSE wake_web_dist_files CONFIGURE_DEPENDS ${wake_web_dist}/*)
set(wake_web_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
    OUTPUT ${wake_web_assets_cpp}
    COMMAND ${CMAKE_COMMAND} -DDIST=${wake_web_dist} -DOUT=${wake_web_assets_cpp}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
    DEPENDS ${wake_web_dist_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
    COMMENT "embedding web/dist"
    VERBATIM)

add_library(wake_web
    metrics_json.cpp
    web_output.cpp
    web_transport.cpp
    ${wake_web_assets_cpp})
add_library(wake::web ALIAS wake_web)
wake_module_include_root(wake_web web)
target_link_libraries(wake_web PUBLIC wake::stream wake::config wake::metrics wake::common
                      PRIVATE wake_ws_engine nlohmann_json::nlohmann_json)
wake_target_defaults(wake_web)
