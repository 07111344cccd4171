// The dds:// source; see dds_source.hpp.
#include "dds/dds_source.hpp"

#include <atomic>

#include <asio/post.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <fastdds/dds/topic/Topic.hpp>

#include "codec/ship_state_datagram.hpp"
#include "config/toml_reader.hpp"
#include "dds/dds_uri.hpp"
#include "dds/participant.hpp"
#include "dds/samples.hpp"
#include "ingest/source_base.hpp"
#include "wake/v1/ship_state.pb.h"
#include "wake/v1/wake.h"

namespace wake::dds {

namespace {

struct DdsSourceOptions final : ingest::SourceOptions {
    std::string profiles_file;
    std::uint32_t max_vessels = 10000;
};

class DdsSource final : public ingest::SourceBase, private fdds::DataReaderListener {
public:
    DdsSource(std::string uri, const DdsSourceOptions& options, ingest::SourceContext context)
        : SourceBase(std::move(uri), std::move(context.sink), std::move(context.clock)),
          options_(options),
          executor_(std::move(context.executor)) {}
    ~DdsSource() override { stop(); }

    [[nodiscard]] common::SetupResult<> start() override {
        auto parsed = parse_dds_uri(uri());
        if (!parsed) return parsed.error();
        auto p = Participant::open(*parsed, "waked-source", options_.profiles_file);
        if (!p) return p.error();
        participant_ = std::move(*p);
        ReaderTuning tuning;
        tuning.max_instances = static_cast<std::int32_t>(options_.max_vessels);
        Participant& part = *participant_;
        // Both ownership kinds: a host simulator's writers may be of either.
        for (int k = 0; k < 2; ++k) {
            tuning.exclusive = k == 1;
            readers_[static_cast<std::size_t>(k)] = part.subscriber().create_datareader(
                &part.topic(Channel::ship_state), part.reader_qos(Channel::ship_state, tuning),
                this, fdds::StatusMask::data_available());
            if (readers_[static_cast<std::size_t>(k)] == nullptr) {
                participant_.reset();
                return common::SetupError{"cannot make the DDS reader of " + uri() +
                                          " (Fast DDS logs why on stderr)"};
            }
        }
        set_live();
        return {};
    }

    void stop() noexcept override {
        if (participant_ == nullptr) return;
        // No listener call runs once the participant is gone; a drain already posted finds
        // no readers.
        for (fdds::DataReader*& r : readers_) {
            if (r != nullptr) (void)r->set_listener(nullptr);
        }
        stopped_.store(true);
        participant_.reset();
        readers_ = {};
        set_state(ingest::SourceState::stopped);
    }

private:
    // A DDS thread: the samples are taken on the source's own.
    void on_data_available(fdds::DataReader* /*reader*/) override {
        if (posted_.exchange(true)) return;
        asio::post(executor_, [this] { drain(); });
    }

    void drain() {
        posted_.store(false);
        if (stopped_.load() || participant_ == nullptr) return;
        msgs::ShipState_ sample;
        fdds::SampleInfo info;
        for (fdds::DataReader* r : readers_) {
            while (r != nullptr &&
                   r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
                if (!info.valid_data) continue;
                counters().add_datagram(0);
                to_ship_state(sample, state_);
                codec::Result<codec::Observation> o = codec::ship_state_observation(state_);
                if (!o) {
                    counters().add_reject(o.error());
                } else {
                    hand_on(std::move(*o), now_s());
                }
                counters().add_line();
            }
        }
        // Samples that never deserialized, counted as records that did not parse: after the
        // takes, which deserialize them, so that a rogue burst with nothing after it is
        // counted too.
        const std::uint64_t malformed = participant_->malformed(Channel::ship_state);
        for (; malformed_seen_ < malformed; ++malformed_seen_) {
            counters().add_datagram(0);
            counters().add_reject(codec::Error::bad_record);
            counters().add_line();
        }
    }

    DdsSourceOptions options_;
    asio::any_io_executor executor_;
    std::unique_ptr<Participant> participant_;
    std::array<fdds::DataReader*, 2> readers_{};
    std::atomic<bool> posted_{false};
    std::atomic<bool> stopped_{false};
    std::uint64_t malformed_seen_ = 0;
    v1::ShipState state_;
};

class DdsSourceKind final : public ingest::SourceKind {
public:
    [[nodiscard]] std::string_view scheme() const noexcept override { return "dds"; }
    [[nodiscard]] std::string_view form() const noexcept override { return dds_uri_form; }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return check_dds_uri(uri);
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const ingest::SourceOptions>> read_options(
        const ingest::SourceSetting& setting) const override {
        auto o = std::make_shared<DdsSourceOptions>();
        if (setting.table != nullptr) {
            setting.table->text("profiles", o->profiles_file)
                .count("max_vessels", o->max_vessels, 1, 1000000);
            if (auto s = setting.table->status(); !s) return s.error();
        }
        return std::shared_ptr<const ingest::SourceOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<ingest::Source> make(
        const std::string& uri, const ingest::SourceOptions& options,
        ingest::SourceContext context) const override {
        return std::make_unique<DdsSource>(uri, dynamic_cast<const DdsSourceOptions&>(options),
                                           std::move(context));
    }
};

}  // namespace

const ingest::SourceKind& dds_source_kind() {
    static const DdsSourceKind kind;
    return kind;
}

}  // namespace wake::dds
