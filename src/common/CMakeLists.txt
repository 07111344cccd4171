# wake::common: header-only helpers that several modules need and none of them owns, so that
# each is written once: protobuf varints (the stream's framing and packed fields, the ShipState
# datagrams, the bridge simulator), host:port text with IPv6 in brackets (ingest, stream,
# daemon), the tools' `--size WxH`, and the one expected-style Result with the SetupError that
# every setup path returns. An INTERFACE target: a user, the render client's library
# and the codec among them, gains no link dependency. Pure: the standard library alone
# (tests/unit/common/purity_test enforces the include list).
add_library(wake_common INTERFACE)
add_library(wake::common ALIAS wake_common)
wake_module_include_root(wake_common common)
target_compile_features(wake_common INTERFACE cxx_std_20)
