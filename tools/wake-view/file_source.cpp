// Playing a recorded stream back; see file_source.hpp.
#include "file_source.hpp"

#include <algorithm>
#include <fstream>
#include <utility>

#include "stream/wire.hpp"

namespace wake::view {

common::SetupResult<std::unique_ptr<FileSource>> FileSource::open(const std::string& path,
                                                                  bool all_at_once) {
    std::ifstream in{path, std::ios::binary};
    if (!in) return common::SetupError{"cannot read " + path, common::SetupError::Kind::unreadable};
    // Not make_unique: the constructor is private, so that only a recording read whole exists.
    std::unique_ptr<FileSource> source{new FileSource{path, all_at_once}};
    std::vector<v1::ServerMessage>& messages = source->messages_;
    const auto refused = [&](const char* why) {
        return common::SetupError{path + ": message " + std::to_string(messages.size() + 1) + why};
    };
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
                return refused(": a size that is not a varint or too large");
            }
            v1::ServerMessage m;
            if (!m.ParseFromArray(n.body.data(), static_cast<int>(n.body.size()))) {
                return refused(": not a ServerMessage");
            }
            source->bytes_ += n.body.size();
            messages.push_back(std::move(m));
        }
        if (got == 0) break;
    }
    if (reader.buffered() > 0) {
        return common::SetupError{path + ": ends inside message " +
                                  std::to_string(messages.size() + 1)};
    }
    for (const v1::ServerMessage& m : messages) {
        if (m.has_fleet()) {
            source->first_time_s_ = m.fleet().time_s();
            break;
        }
    }
    return source;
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
