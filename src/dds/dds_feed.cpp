// The DDS feed of a render client; see dds_feed.hpp.
#include "dds/dds_feed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <type_traits>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds/participant.hpp"
#include "dds/samples.hpp"
#include "stream/client/births.hpp"
#include "wake/v1/wake.h"

namespace wake::dds {

namespace {

using Clock = std::chrono::steady_clock;

// More ticks than this between what the feed handed out and the newest sample (a publisher
// that came back after a long pause, a clock that jumped): start again from a snapshot.
constexpr std::uint64_t max_catch_up_ticks = 600;

class Wakeup final : public fdds::DataReaderListener {
public:
    void on_data_available(fdds::DataReader* /*reader*/) override {
        {
            const std::lock_guard lock{mutex};
            ready = true;
        }
        cv.notify_all();
    }
    void on_subscription_matched(fdds::DataReader* /*reader*/,
                                 const fdds::SubscriptionMatchedStatus& /*status*/) override {
        on_data_available(nullptr);
    }

    std::mutex mutex;
    std::condition_variable cv;
    bool ready = false;
};

double seconds_of(const eprosima::fastrtps::rtps::Time_t& t) {
    return static_cast<double>(t.seconds()) + static_cast<double>(t.nanosec()) * 1e-9;
}

// `in` as of a frame `age` ticks after its own: every run that much older.
void age_into(const v1::BirthsFrame_VesselBirths& in, std::uint64_t age,
              v1::BirthsFrame_VesselBirths& out) {
    out = in;
    if (age == 0) return;
    const auto age32 = static_cast<std::uint32_t>(age);
    if (out.run_ages_size() == 0) {
        for (int r = 0; r < out.run_counts_size(); ++r) out.add_run_ages(age32);
    } else {
        for (int r = 0; r < out.run_ages_size(); ++r) out.set_run_ages(r, out.run_ages(r) + age32);
    }
}

}  // namespace

bool DdsFeed::decodes(const v1::BirthsFrame_VesselBirths& vb, std::uint64_t tick, double step_s) {
    // Decoded once here, so that a rogue writer's bytes are refused as one sample's and never
    // reach the births sync, which would take the whole feed for out of step.
    particles_.clear();
    runs_.clear();
    return client::decode_births(vb, tick, step_s, particles_, runs_) == client::BirthsError::none;
}

struct DdsFeed::Impl {
    std::unique_ptr<Participant> participant;
    Wakeup wakeup;
    // Per ownership kind (shared, exclusive): fleet, births, live set.
    std::array<fdds::DataReader*, 2> fleet{};
    std::array<fdds::DataReader*, 2> births{};
    std::array<fdds::DataReader*, 2> live{};
    // Instance → key, for the instances that lose their writers (no valid data then).
    struct HandleHash {
        std::size_t operator()(const fdds::InstanceHandle_t& h) const noexcept {
            std::size_t x = 0;
            for (std::size_t i = 0; i < 16; ++i) x = x * 131 + h.value[i];
            return x;
        }
    };
    std::unordered_map<fdds::InstanceHandle_t, std::string, HandleHash> keys;
    double sample_time_s = 0.0;  // the source timestamp of the sample being rebased
    Clock::time_point head_seen_at{};
    Clock::time_point first_sample_at{};
};

DdsFeed::DdsFeed(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

DdsFeed::~DdsFeed() = default;

common::SetupResult<std::unique_ptr<DdsFeed>> DdsFeed::open(const DdsUri& uri,
                                                            DdsFeedOptions options) {
    auto participant = Participant::open(uri, "wake-feed", options.profiles_file);
    if (!participant) return participant.error();
    auto impl = std::make_unique<Impl>();
    impl->participant = std::move(*participant);
    Participant& p = *impl->participant;
    for (int k = 0; k < 2; ++k) {
        const ReaderTuning tuning{.exclusive = k == 1};
        auto make = [&](Channel c) {
            return p.subscriber().create_datareader(
                &p.topic(c), p.reader_qos(c, tuning), &impl->wakeup,
                fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
        };
        impl->fleet[static_cast<std::size_t>(k)] = make(Channel::fleet);
        impl->births[static_cast<std::size_t>(k)] = make(Channel::births);
        impl->live[static_cast<std::size_t>(k)] = make(Channel::live_set);
        if (impl->fleet[static_cast<std::size_t>(k)] == nullptr ||
            impl->births[static_cast<std::size_t>(k)] == nullptr ||
            impl->live[static_cast<std::size_t>(k)] == nullptr) {
            return common::SetupError{"cannot make the DDS readers of " + uri.text +
                                      " (Fast DDS logs why on stderr)"};
        }
    }
    std::unique_ptr<DdsFeed> feed{new DdsFeed{std::move(impl)}};
    feed->options_ = std::move(options);
    return feed;
}

std::optional<std::int64_t> DdsFeed::clock_offset(std::uint64_t clock_id) const {
    const auto it = clock_offsets_.find(clock_id);
    if (it == clock_offsets_.end()) return std::nullopt;
    return it->second;
}

std::vector<std::uint64_t> DdsFeed::clocks() const {
    std::vector<std::uint64_t> out;
    for (const auto& [id, offset] : clock_offsets_) out.push_back(id);
    return out;
}

int DdsFeed::matched_publishers() const noexcept {
    int n = 0;
    for (fdds::DataReader* r : impl_->fleet) {
        fdds::SubscriptionMatchedStatus s;
        if (r != nullptr && r->get_subscription_matched_status(s) == ReturnCode_t::RETCODE_OK) {
            n += s.current_count;
        }
    }
    return n;
}

bool DdsFeed::rebase(std::uint64_t clock_id, std::uint64_t tick, double step_s,
                     std::uint64_t& out) {
    if (step_s_ == 0.0) step_s_ = step_s;
    if (std::abs(step_s - step_s_) > 1e-9 * step_s_) return false;
    Impl& m = *impl_;
    auto it = clock_offsets_.find(clock_id);
    if (it == clock_offsets_.end()) {
        // A clock first heard: lined up with the feed's, the wall clock's ticks since 1970, by
        // the sample's source time (the publisher's wall clock), to the nearest tick. Every
        // publisher's ticks, and every particle's birth, are then far from 0 whichever was
        // heard first and however young it is.
        const auto mapped = static_cast<std::int64_t>(std::llround(m.sample_time_s / step_s_));
        it = clock_offsets_.emplace(clock_id, mapped - static_cast<std::int64_t>(tick)).first;
        ++stats_.clocks;
    }
    const std::int64_t t = static_cast<std::int64_t>(tick) + it->second;
    if (t < 0) return false;
    out = static_cast<std::uint64_t>(t);
    return true;
}

void DdsFeed::drain() {
    Impl& m = *impl_;
    const auto now = Clock::now();
    auto saw = [&](std::uint64_t t) {
        if (!started_) {
            started_ = true;
            head_ = t;
            next_tick_ = t;
            m.head_seen_at = now;
            m.first_sample_at = now;
        } else if (t > head_) {
            head_ = t;
            m.head_seen_at = now;
        }
    };
    fdds::SampleInfo info;
    msgs::FleetState_ fleet;
    for (fdds::DataReader* r : m.fleet) {
        while (r->take_next_sample(&fleet, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) {
                if (info.instance_state == fdds::ALIVE_INSTANCE_STATE) continue;
                const auto k = m.keys.find(info.instance_handle);
                if (k == m.keys.end()) continue;
                if (vessels_.erase(k->second) != 0) ++stats_.vessels_gone;
                m.keys.erase(k);
                continue;
            }
            v1::FleetState_Vessel vessel;
            if (to_vessel(fleet, vessel) != SampleError::none) {
                ++stats_.bad_samples;
                continue;
            }
            m.sample_time_s = seconds_of(info.source_timestamp);
            std::uint64_t t = 0;
            if (!rebase(fleet.clock_id(), fleet.tick(), fleet.step_s(), t)) {
                ++stats_.foreign_samples;
                continue;
            }
            if (!has_origin_) {
                has_origin_ = true;
                origin_lat_deg_ = fleet.origin_lat_deg();
                origin_lon_deg_ = fleet.origin_lon_deg();
            } else if (fleet.origin_lat_deg() != origin_lat_deg_ ||
                       fleet.origin_lon_deg() != origin_lon_deg_) {
                ++stats_.foreign_samples;  // another world frame: its east/north mean else
                continue;
            }
            ++stats_.fleet_samples;
            stats_.payload_bytes += msgs::FleetState_::getCdrSerializedSize(fleet);
            VesselState& v = vessels_[fleet.key()];
            v.fleet = std::move(vessel);
            v.has_fleet = true;
            v.record_tick = t;
            v.shard = fleet.shard();
            m.keys[info.instance_handle] = fleet.key();
        }
    }
    // A births entry or a live set checked and decoded once (decodes()): one that fails is
    // refused alone, counted, and never reaches the births sync.
    const auto valid = [&](const auto& sample, std::uint64_t tick, double step_s,
                           v1::BirthsFrame_VesselBirths& vb) {
        if (to_vessel_births(sample, 0, vb) == SampleError::none && decodes(vb, tick, step_s)) {
            return true;
        }
        ++stats_.bad_samples;
        return false;
    };
    // A sample's tick on the feed's clock (its source time, the sample's clock), or none,
    // counted, where it is foreign.
    const auto rebased = [&](std::uint64_t clock_id, std::uint64_t tick,
                             double step_s) -> std::optional<std::uint64_t> {
        m.sample_time_s = seconds_of(info.source_timestamp);
        std::uint64_t t = 0;
        if (!rebase(clock_id, tick, step_s, t)) {
            ++stats_.foreign_samples;
            return std::nullopt;
        }
        return t;
    };
    msgs::Births_ births;
    std::vector<std::pair<std::size_t, v1::BirthsFrame_VesselBirths>> taken;
    for (fdds::DataReader* r : m.births) {
        while (r->take_next_sample(&births, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            if (check_births(births) != SampleError::none) {
                ++stats_.bad_samples;
                continue;
            }
            taken.clear();
            for (std::size_t k = 0; k < births.vessels().size(); ++k) {
                v1::BirthsFrame_VesselBirths vb;
                if (valid(births.vessels()[k], births.tick(), births.step_s(), vb)) {
                    taken.emplace_back(k, std::move(vb));
                }
            }
            if (has_origin_ && (births.origin_lat_deg() != origin_lat_deg_ ||
                                births.origin_lon_deg() != origin_lon_deg_)) {
                ++stats_.foreign_samples;
                continue;
            }
            const std::optional<std::uint64_t> t =
                rebased(births.clock_id(), births.tick(), births.step_s());
            if (!t) continue;
            ++stats_.births_parts;
            stats_.payload_bytes += msgs::Births_::getCdrSerializedSize(births);
            for (auto& [k, vb] : taken) {
                const msgs::VesselBirths_& e = births.vessels()[k];
                ++stats_.births_samples;
                VesselState& v = vessels_[e.key()];
                if (v.has_fleet && births.shard() != v.shard) {
                    ++stats_.other_shard;
                    continue;
                }
                if (v.live_taken && *t <= v.live_tick) {
                    ++stats_.births_stale;
                    continue;
                }
                // Before its record, the first shard's entry of a tick is kept.
                const auto [slot, fresh] = v.births.try_emplace(*t);
                if (!fresh && !v.has_fleet) continue;
                Entry& entry = slot->second;
                entry.shard = births.shard();
                entry.births = std::move(vb);
                entry.pose.Clear();
                pose_into(e, entry.pose);
                saw(*t);
            }
        }
    }
    msgs::LiveSet_ live;
    for (fdds::DataReader* r : m.live) {
        while (r->take_next_sample(&live, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            v1::BirthsFrame_VesselBirths vb;
            if (!valid(live, live.tick(), live.step_s(), vb)) continue;
            const std::optional<std::uint64_t> t =
                rebased(live.clock_id(), live.tick(), live.step_s());
            if (!t) continue;
            stats_.payload_bytes += msgs::LiveSet_::getCdrSerializedSize(live);
            ++stats_.live_sets;
            VesselState& v = vessels_[live.key()];
            if (v.live_pending && *t <= v.pending_live_tick) continue;
            v.live_pending = true;
            v.pending_live_tick = *t;
            v.pending_live = std::move(vb);
            saw(*t);
        }
    }
}

void DdsFeed::flush(Clock::time_point now) {
    if (!started_) return;
    if (!snapshot_sent_) {
        // The first frame waits for every vessel's live set (transient-local: the publisher
        // sends what it holds once the reliable handshake is done, a heartbeat after the
        // best-effort births began to come), or join_wait at most.
        bool every = false;
        for (const auto& [key, v] : vessels_) {
            if (!v.has_fleet) continue;
            every = v.live_pending;
            if (!every) break;
        }
        if (!every && now - impl_->first_sample_at < options_.join_wait) return;
        next_tick_ = head_;
        emit(next_tick_);
        ++next_tick_;
    }
    if (head_ > next_tick_ + max_catch_up_ticks) {
        next_tick_ = head_;
        snapshot_sent_ = false;
        return;
    }
    while (head_ > next_tick_ ||
           (head_ == next_tick_ && now - impl_->head_seen_at >= options_.flush_after)) {
        emit(next_tick_);
        ++next_tick_;
        if (head_ < next_tick_) break;
    }
}

void DdsFeed::emit(std::uint64_t tick) {
    v1::ServerMessage fleet_message;
    v1::FleetState& fs = *fleet_message.mutable_fleet();
    fs.set_tick(tick);
    fs.set_time_s(static_cast<double>(tick) * step_s_);
    fs.set_origin_lat_deg(origin_lat_deg_);
    fs.set_origin_lon_deg(origin_lon_deg_);
    v1::ServerMessage births_message;
    v1::BirthsFrame& bf = *births_message.mutable_births();
    bf.set_tick(tick);
    bf.set_time_s(static_cast<double>(tick) * step_s_);
    bf.set_step_s(step_s_);
    const bool snapshot = !snapshot_sent_;
    bf.set_live_set(snapshot);
    for (auto it = vessels_.begin(); it != vessels_.end();) {
        VesselState& v = it->second;
        if (!v.has_fleet) {
            // Births of a vessel whose FleetState_ has not come (yet): kept a while.
            while (!v.births.empty() && v.births.begin()->first + max_catch_up_ticks < tick) {
                v.births.erase(v.births.begin());
            }
            it = v.births.empty() && !v.live_pending ? vessels_.erase(it) : std::next(it);
            continue;
        }
        // Entries of another shard than the record's go; the newest pose up to the tick is
        // where the vessel is in this frame.
        for (auto b = v.births.begin(); b != v.births.end() && b->first <= tick;) {
            if (b->second.shard != v.shard) {
                ++stats_.other_shard;
                b = v.births.erase(b);
                continue;
            }
            if (!v.has_pose || b->first > v.pose_tick) {
                v.pose = b->second.pose;
                v.has_pose = true;
                v.pose_tick = b->first;
            }
            ++b;
        }
        v1::FleetState_Vessel& vessel = *fs.add_vessels();
        // The record where it is newer than the pose and not of a later tick than this one.
        if (v.has_pose && (v.pose_tick >= v.record_tick || v.record_tick > tick)) {
            vessel = v.pose;
            vessel.set_key(v.fleet.key());
            vessel.set_mmsi(v.fleet.mmsi());
            vessel.set_name(v.fleet.name());
            *vessel.mutable_sources() = v.fleet.sources();
        } else {
            vessel = v.fleet;
        }
        const bool live_due = v.live_pending && v.pending_live_tick <= tick &&
                              (snapshot || !v.live_taken || v.pending_live_tick > v.live_tick);
        if (snapshot) {
            // One entry a vessel (a snapshot's entries are whole sets): its live set, else
            // what it had born at this tick. Births after an older live set's tick come in the
            // next frame, aged.
            v.recent.clear();
            if (live_due) {
                age_into(v.pending_live, tick - v.pending_live_tick, *bf.add_vessels());
                v.live_tick = v.pending_live_tick;
                v.live_pending = false;
            } else if (const auto b = v.births.find(tick); b != v.births.end()) {
                v1::BirthsFrame_VesselBirths& e = *bf.add_vessels();
                e = b->second.births;
                e.set_live_set(true);
                v.live_tick = tick;
            } else {
                v.live_tick = tick;
            }
            v.live_taken = true;
            v.births_seen = true;
            v.last_births = v.live_tick;
            v.births.erase(v.births.begin(), v.births.upper_bound(v.live_tick));
            ++it;
            continue;
        }
        if (live_due) {
            age_into(v.pending_live, tick - v.pending_live_tick, *bf.add_vessels());
            v.live_tick = v.pending_live_tick;
            v.live_taken = true;
            v.live_pending = false;
            // Its births up to the live set's tick are in it: none of them is lost.
            if (!v.births_seen || v.last_births < v.live_tick) v.last_births = v.live_tick;
            v.births_seen = true;
            // What it had taken since the live set's tick, again after it.
            while (!v.recent.empty() && v.recent.front().tick <= v.live_tick) v.recent.pop_front();
            for (const Recent& r : v.recent) age_into(r.births, tick - r.tick, *bf.add_vessels());
        }
        for (auto b = v.births.begin(); b != v.births.end() && b->first <= tick;) {
            const std::uint64_t t = b->first;
            if (v.live_taken && t <= v.live_tick) {
                ++stats_.births_stale;
            } else {
                if (t < tick) ++stats_.births_late;
                if (v.births_seen && t > v.last_births + 1) {
                    stats_.births_lost += t - v.last_births - 1;
                }
                if (!v.births_seen || t > v.last_births) v.last_births = t;
                v.births_seen = true;
                age_into(b->second.births, tick - t, *bf.add_vessels());
                v.recent.push_back({t, std::move(b->second.births)});
                while (v.recent.size() > options_.recent_ticks) v.recent.pop_front();
            }
            b = v.births.erase(b);
        }
        ++it;
    }
    snapshot_sent_ = true;
    ++stats_.ticks;
    out_.push_back(std::move(fleet_message));
    out_.push_back(std::move(births_message));
}

std::error_code DdsFeed::read(v1::ServerMessage& out, Timeout timeout) {
    const auto deadline = Clock::now() + timeout;
    Wakeup& w = impl_->wakeup;
    for (;;) {
        if (!out_.empty()) {
            out = std::move(out_.front());
            out_.pop_front();
            return {};
        }
        {
            const std::lock_guard lock{w.mutex};
            w.ready = false;
        }
        drain();
        const auto now = Clock::now();
        flush(now);
        if (!out_.empty()) continue;
        if (now >= deadline) return std::make_error_code(std::errc::timed_out);
        auto until = deadline;
        if (started_ && !snapshot_sent_) {
            until = std::min(until, impl_->first_sample_at + options_.join_wait);
        } else if (started_ && head_ == next_tick_) {
            until = std::min(until, impl_->head_seen_at + options_.flush_after);
        }
        std::unique_lock lock{w.mutex};
        w.cv.wait_until(lock, until, [&] { return w.ready; });
    }
}

}  // namespace wake::dds
