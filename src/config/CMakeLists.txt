# wake::config: TOML (toml++) into the model's inputs, with file:line: key: problem errors.
add_library(wake_config loaders.cpp toml_reader.cpp)
add_library(wake::config ALIAS wake_config)
wake_module_include_root(wake_config config)
target_link_libraries(wake_config PUBLIC wake::model tomlplusplus::tomlplusplus)
wake_target_defaults(wake_config)
