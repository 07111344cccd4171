# wake::config: TOML (toml++) into the model's inputs and the Modbus register maps, with
# file:line: key: problem errors.
#
# config/modbus/default.toml is built in (the map "default"): its text becomes a source file at
# configure time, and CMake configures again when it changes.
set(_wake_modbus_map ${PROJECT_SOURCE_DIR}/config/modbus/default.toml)
file(READ ${_wake_modbus_map} WAKE_MODBUS_DEFAULT_MAP)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_wake_modbus_map})
configure_file(modbus_default_map.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/modbus_default_map.cpp @ONLY)

add_library(wake_config loaders.cpp modbus_map.cpp toml_reader.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/modbus_default_map.cpp)
add_library(wake::config ALIAS wake_config)
wake_module_include_root(wake_config config)
target_link_libraries(wake_config PUBLIC wake::model wake::codec tomlplusplus::tomlplusplus)
wake_target_defaults(wake_config)
