# wake::uri: URIs split once for every scheme (feeds, the stream, the metrics). Pure, no
# dependency beyond header-only wake::common (its SetupResult): the stream's client library
# links it too.
add_library(wake_uri uri.cpp)
add_library(wake::uri ALIAS wake_uri)
wake_module_include_root(wake_uri uri)
target_link_libraries(wake_uri PUBLIC wake::common)
wake_target_defaults(wake_uri)
