find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(wake_snapshot_lib snapshot.cpp)
target_include_directories(wake_snapshot_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wake_snapshot_lib PUBLIC wake::model wake::raster
                      PRIVATE nlohmann_json::nlohmann_json)
wake_target_defaults(wake_snapshot_lib)

add_executable(wake-snapshot main.cpp)
target_link_libraries(wake-snapshot PRIVATE wake_snapshot_lib wake::config wake::common wake::version
                      CLI11::CLI11)
wake_target_defaults(wake-snapshot)
