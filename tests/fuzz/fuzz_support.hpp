// What the fuzz targets share: the libFuzzer entry point's signature, and a sink that reads
// every field of a decoded result so that a value built from uninitialised or freed memory is
// used (and seen by the sanitizers), not merely returned.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace wake::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) noexcept {
    return {reinterpret_cast<const char*>(data), size};
}

/// Keeps `value` alive in the optimiser's eyes without printing it.
template <class T>
inline void consume(const T& value) noexcept {
    asm volatile("" : : "r"(&value) : "memory");
}

}  // namespace wake::fuzz
