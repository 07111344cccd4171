# wake::client tests: an executable linking the client library and nothing else, so that it
# builds at all shows the library needs no server, model or GeographicLib.
wake_unit_test(client_test SOURCES births_sync_test.cpp live_set_test.cpp purity_test.cpp
               LIBS wake::client)
