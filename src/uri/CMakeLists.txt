# wake::uri: URIs split once for every scheme (feeds, the stream, the metrics). Pure, no
# dependencies: the stream's client library links it too.
add_library(wake_uri uri.cpp)
add_library(wake::uri ALIAS wake_uri)
wake_module_include_root(wake_uri uri)
wake_target_defaults(wake_uri)
