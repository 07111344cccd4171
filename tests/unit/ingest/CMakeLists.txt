wake_unit_test(ingest_test
    SOURCES observation_queue_test.cpp udp_uri_test.cpp
    LIBS wake::ingest)
