wake_unit_test(ingest_test
    SOURCES can_test.cpp log_pacer_test.cpp modbus_uri_test.cpp observation_queue_test.cpp source_base_test.cpp
            udp_uri_test.cpp
    LIBS wake::ingest)
