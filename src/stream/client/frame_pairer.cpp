// Frame pairing in both modes; see frame_pairer.hpp.
#include "stream/client/frame_pairer.hpp"

namespace wake::client {

bool FramePairer::take(const v1::ServerMessage& msg) {
    switch (msg.message_case()) {
        case v1::ServerMessage::kFleet:
            fleet_ = msg.fleet();
            has_fleet_ = true;
            live_set_.take(fleet_);
            return false;
        case v1::ServerMessage::kParticles:
            particles_ = msg.particles();
            ++frames_;
            return true;
        case v1::ServerMessage::kBirths:
            last_births_ = live_set_.take(msg.births());
            if (!live_set_.in_step()) return false;
            live_set_.frame(particles_);
            ++frames_;
            return true;
        case v1::ServerMessage::MESSAGE_NOT_SET:
            break;
    }
    return false;  // a newer server's message: not ours to show
}

}  // namespace wake::client
