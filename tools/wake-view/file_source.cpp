// Playing a recorded stream back; see file_source.hpp.
#include "file_source.hpp"

#include <algorithm>
#include <fstream>

#include "stream/wire.hpp"

namespace wake::view {

FileSource::FileSource(const std::string& path, bool all_at_once)
    : path_(path), all_at_once_(all_at_once) {
    std::ifstream in{path, std::ios::binary};
    if (!in) {
        error_ = "cannot read " + path;
        return;
    }
    // Read a piece at a time straight into the reader: a long recording is not held twice.
    stream::FrameReader reader{stream::max_server_message_bytes};
    for (;;) {
        const auto room = reader.prepare(64 * 1024);
        in.read(reinterpret_cast<char*>(room.data()), static_cast<std::streamsize>(room.size()));
        const auto got = static_cast<std::size_t>(in.gcount());
        reader.commit(got);
        for (;;) {
            const stream::FrameReader::Next n = reader.next();
            if (n.status == stream::FrameReader::Status::need_more) break;
            if (n.status != stream::FrameReader::Status::message) {
                error_ = path + ": message " + std::to_string(messages_.size() + 1) +
                         ": a size that is not a varint or too large";
                return;
            }
            v1::ServerMessage m;
            if (!m.ParseFromArray(n.body.data(), static_cast<int>(n.body.size()))) {
                error_ = path + ": message " + std::to_string(messages_.size() + 1) +
                         ": not a ServerMessage";
                return;
            }
            bytes_ += n.body.size();
            messages_.push_back(std::move(m));
        }
        if (got == 0) break;
    }
    if (reader.buffered() > 0) {
        error_ = path + ": ends inside message " + std::to_string(messages_.size() + 1);
        return;
    }
    for (const v1::ServerMessage& m : messages_) {
        if (m.has_fleet()) {
            first_time_s_ = m.fleet().time_s();
            break;
        }
    }
}

std::string FileSource::state() const {
    return next_ < messages_.size() ? "playing " + path_ : "played " + path_;
}

void FileSource::take(std::vector<render::Incoming>& out) {
    const auto now = std::chrono::steady_clock::now();
    if (next_ == 0) started_ = now;
    const double elapsed = std::chrono::duration<double>(now - started_).count();
    while (next_ < messages_.size()) {
        v1::ServerMessage& m = messages_[next_];
        // In a window: a tick's messages once its time has come.
        if (!all_at_once_ && m.has_fleet() && m.fleet().time_s() - first_time_s_ > elapsed) break;
        out.push_back({1, now, std::move(m)});
        ++next_;
    }
}

}  // namespace wake::view
