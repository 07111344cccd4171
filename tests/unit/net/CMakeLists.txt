# wake::net tests (label `unit`): the TCP listener over loopback on ephemeral ports, and the
# module's include list.
wake_unit_test(net_test SOURCES tcp_listener_test.cpp LIBS wake::net)

wake_unit_test(net_purity_test SOURCES purity_test.cpp LIBS wake::net)
