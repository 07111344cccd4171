# Unit tests of wake::track (label `unit`).
wake_unit_test(tracker_test SOURCES tracker_test.cpp LIBS wake::track)

wake_unit_test(track_purity_test SOURCES purity_test.cpp LIBS wake::track)
