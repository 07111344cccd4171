# Unit tests of wake::common (label `unit`).
wake_unit_test(common_test SOURCES varint_test.cpp host_port_test.cpp picture_size_test.cpp
               result_test.cpp
               LIBS wake::common)

wake_unit_test(common_purity_test SOURCES purity_test.cpp LIBS wake::common)
