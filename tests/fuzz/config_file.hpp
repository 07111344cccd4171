// For the configuration fuzz targets: the loaders read files, so each input is written to a
// file of this process's own (in /dev/shm when there is one: no disk I/O per execution).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace wake::fuzz {

inline std::string write_input_file(const std::uint8_t* data, std::size_t size, const char* ext) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path dir =
        fs::is_directory("/dev/shm", ec) ? fs::path{"/dev/shm"} : fs::temp_directory_path();
    const fs::path file = dir / ("wake-fuzz-" + std::to_string(::getpid()) + ext);
    std::ofstream out{file, std::ios::binary | std::ios::trunc};
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return file.string();
}

}  // namespace wake::fuzz
