# Unit tests of wake::metrics (label `unit`).
wake_unit_test(metrics_test SOURCES registry_test.cpp LIBS wake::metrics)
wake_unit_test(metrics_purity_test SOURCES purity_test.cpp LIBS wake::metrics)
