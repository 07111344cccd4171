wake_unit_test(daemon_test SOURCES http_request_test.cpp journal_log_test.cpp
    metrics_server_test.cpp plugin_kinds_test.cpp protobuf_log_test.cpp worker_pool_test.cpp
    LIBS wake_daemon_core)
