# The web port against a real waked (src/web): HTTP, WebSocket, the API, caps and garbage.
find_package(nlohmann_json REQUIRED)

# The tests' WebSocket client, over websocketpp as C++17 (ws_client.hpp).
add_library(wake_test_ws_client STATIC ws_client.cpp)
target_include_directories(wake_test_ws_client PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(wake_test_ws_client SYSTEM PRIVATE ${WAKE_WEBSOCKETPP_INCLUDE})
set_target_properties(wake_test_ws_client PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                      CXX_EXTENSIONS OFF)
target_compile_options(wake_test_ws_client PRIVATE -Wall -Wextra)

add_executable(web_test web_test.cpp)
target_link_libraries(web_test PRIVATE GTest::gtest GTest::gtest_main wake_test_ws_client
                      wake::stream_client wake::codec nlohmann_json::nlohmann_json)
target_include_directories(web_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                           ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(web_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wake_target_defaults(web_test)
add_dependencies(web_test waked wake-bridge-sim)
gtest_discover_tests(web_test PROPERTIES LABELS integration TIMEOUT 120)

# The C++ client library's positions at a recording's last tick, which the page's own decoder
# (web/src, under node) must equal within quantization.
add_executable(wake-births-positions births_positions.cpp)
target_link_libraries(wake-births-positions PRIVATE wake::client nlohmann_json::nlohmann_json)
wake_target_defaults(wake-births-positions)

add_test(NAME WebPage.DecodesAndPlacesParticlesAsTheClientLibraryDoes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/node_tests.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:wake-births-positions>)
set_tests_properties(WebPage.DecodesAndPlacesParticlesAsTheClientLibraryDoes PROPERTIES
                     LABELS conformance TIMEOUT 120)

# The page in Debian's Chromium against real waked and wake-bridge-sim processes
# (browser/page.test.mjs), one CTest test per test of the file. Run from web/, whose
# node_modules holds puppeteer-core (tools/wake.sh installs it with `npm ci`).
find_program(WAKE_NODE node)
if(NOT WAKE_NODE)
    set(WAKE_NODE node)  # ctest then says that it finds no node
endif()
set(wake_browser_tests StreamsTheFleet ReconnectsAfterWakedRestarts ServesNothingOutsideItsAssets
    RefusesASecondOrigin FiftySocketsAtOnce)
set(wake_browser_env WAKED_BIN=$<TARGET_FILE:waked>
    WAKE_BRIDGE_SIM_BIN=$<TARGET_FILE:wake-bridge-sim> WAKE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    CHROMIUM=/usr/bin/chromium)
# The comparison with wake-view needs wake-view (WAKE_BUILD_RENDER).
if(TARGET wake-view)
    list(APPEND wake_browser_tests DrawsWhatWakeViewDraws)
    list(APPEND wake_browser_env WAKE_VIEW_BIN=$<TARGET_FILE:wake-view>)
endif()
foreach(name IN LISTS wake_browser_tests)
    add_test(NAME WebBrowser.${name}
             COMMAND ${WAKE_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/browser/page.test.mjs
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
    set_tests_properties(WebBrowser.${name} PROPERTIES LABELS integration TIMEOUT 300
                         ENVIRONMENT "${wake_browser_env};WAKE_BROWSER_TEST=${name}")
endforeach()
