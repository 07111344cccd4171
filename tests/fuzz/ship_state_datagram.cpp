// Fuzz target: the protobuf ShipState datagram parser (wake::codec::decode_ship_state_
// datagram), what a UDP source does with a datagram that starts with "WKS1". The input is the
// datagram after the magic: a mutated magic would only exercise the one comparison.
#include <string>

#include "codec/ship_state_datagram.hpp"
#include "fuzz_support.hpp"
#include "protobuf_quiet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string datagram{wake::codec::ship_state_magic};
    datagram.append(wake::fuzz::as_text(data, size));
    if (!wake::codec::is_ship_state_datagram(datagram)) __builtin_trap();
    std::size_t decoded = 0;
    wake::codec::decode_ship_state_datagram(datagram,
                                            [&](wake::codec::Result<wake::codec::Observation>&& r) {
                                                if (!r.has_value()) {
                                                    wake::fuzz::consume(r.error());
                                                    return;
                                                }
                                                wake::fuzz::consume(*r);
                                                decoded += r->sentence.size();
                                                if (r->vessel_key) decoded += r->vessel_key->size();
                                            });
    wake::fuzz::consume(decoded);
    return 0;
}
