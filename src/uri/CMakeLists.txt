# wake::uri: URIs split once for every scheme (feeds, the stream, the metrics). Pure, no
# dependencies: the stream's client library links it too.
add_library(wake_uri uri.cpp)
add_library(wake::uri ALIAS wake_uri)
target_include_directories(wake_uri PUBLIC ${PROJECT_SOURCE_DIR}/src)
wake_target_defaults(wake_uri)
