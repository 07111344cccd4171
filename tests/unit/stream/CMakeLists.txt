# wake::stream tests: wire framing and URIs, encoding, snapshots from the model, the server
# over loopback on ephemeral ports, and wake-tap.
wake_unit_test(stream_test
    SOURCES wire_test.cpp encoder_test.cpp snapshot_test.cpp server_test.cpp purity_test.cpp
            births_test.cpp frame_build_test.cpp
            log_limiter_test.cpp
    LIBS wake::stream)

# Replaces global operator new to count allocations, so it gets an executable of its own.
wake_unit_test(stream_alloc_test SOURCES snapshot_alloc_test.cpp LIBS wake::stream)

wake_unit_test(tap_test SOURCES tap_test.cpp LIBS wake_tap_lib wake::stream)
target_compile_definitions(tap_test PRIVATE WAKE_TAP_BINARY="$<TARGET_FILE:wake-tap>")
add_dependencies(tap_test wake-tap)
