find_package(CLI11 REQUIRED)

# wake-view: a client of the stream like any other (the births client library and the TCP
# client, no server, no model), drawing through wake::render; or a DDS domain's samples through
# the DDS client library's feed.
add_executable(wake-view main.cpp stream_reader.cpp dds_reader.cpp file_source.cpp)
target_link_libraries(wake-view PRIVATE wake::render wake::stream_client wake::dds_client wake::common
                      wake::version
                      CLI11::CLI11)
wake_target_defaults(wake-view)
