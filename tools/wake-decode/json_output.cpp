// JSON objects for wake-decode: see json_output.hpp. The texts and the scaling are gpsd 3.22's,
// as `gpsdecode -j` prints them (checked against it over gpsd's sample.aivdm and probes of every
// code value).
#include "json_output.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <variant>

namespace wake::decode {

namespace ais = codec::ais;

namespace {

using json::ObjectWriter;

/// `"dropped":{"magnetic_variation":"sentinel",...}`: the fields the codec dropped while it kept
/// the message (each field once), when there are any; waked counts the same ones in
/// wake_fields_dropped_total.
void put_dropped(ObjectWriter& j, const codec::FieldDrops& dropped) {
    if (dropped.empty()) return;
    ObjectWriter d = j.object("dropped");
    for (const codec::FieldDrop* it = dropped.begin(); it != dropped.end(); ++it) {
        const bool again = std::any_of(
            dropped.begin(), it, [&](const codec::FieldDrop& e) { return e.field == it->field; });
        if (!again)
            d.field(codec::dropped_field_name(it->field), codec::drop_reason_name(it->reason));
    }
    d.close();
}

/// Rounds to `decimals` places, as gpsd's printf formats ("%.1f", "%.6f") show the value.
double rounded(double v, int decimals) {
    const double scale = std::pow(10.0, decimals);
    return std::round(v * scale) / scale;
}

double degrees(std::int32_t ten_thousandth_min) {
    return rounded(ten_thousandth_min / 600000.0, 6);
}

double tenths(unsigned v) {
    return rounded(v / 10.0, 1);
}

ObjectWriter header_json(json::Writer& out, const ais::Header& h, const std::string& device) {
    ObjectWriter j{out};
    j.field("class", "AIS")
        .field("device", device)
        .field("type", h.type)
        .field("repeat", h.repeat)
        .field("mmsi", h.mmsi)
        .field("scaled", true);
    return j;
}

void put_dimensions(ObjectWriter& j, const ais::Dimensions& d) {
    j.field("to_bow", d.to_bow_m)
        .field("to_stern", d.to_stern_m)
        .field("to_port", d.to_port_m)
        .field("to_starboard", d.to_starboard_m);
}

void put_ship_type(ObjectWriter& j, unsigned ship_type) {
    j.field("shiptype", ship_type).field("shiptype_text", ship_type_text(ship_type));
}

void put_epfd(ObjectWriter& j, unsigned epfd) {
    j.field("epfd", epfd).field("epfd_text", epfd_text(epfd));
}

void put_turn(ObjectWriter& j, std::int8_t rot) {
    if (rot == ais::rot_not_available) {
        j.field("turn", "nan");
    } else if (rot == ais::rot_fast_left) {
        j.field("turn", "fastleft");
    } else if (rot == ais::rot_fast_right) {
        j.field("turn", "fastright");
    } else {
        // gpsd prints "%.0f"; nearbyint rounds the same way (to even on ties).
        j.field("turn", static_cast<int>(std::nearbyint(*ais::rot_deg_per_min(rot))));
    }
}

/// `v` as at least two decimal digits, as printf's "%02u" (up to three: codes are 8 bits);
/// past its end.
char* two_digits(char* p, unsigned v) {
    if (v < 10) *p++ = '0';
    return std::to_chars(p, p + 3, v).ptr;
}

void message_json(json::Writer& out, const ais::PositionReportA& m, const std::string& device,
                  const codec::FieldDrops& dropped) {
    ObjectWriter j = header_json(out, m.header, device);
    j.field("status", m.nav_status).field("status_text", nav_status_text(m.nav_status));
    put_turn(j, m.rot_indicator);
    // Only in types 1..3 does gpsd spell out the two special speeds.
    if (m.sog_tenth_kn == ais::sog_not_available) {
        j.field("speed", "nan");
    } else if (m.sog_tenth_kn == ais::sog_fast) {
        j.field("speed", "fast");
    } else {
        j.field("speed", tenths(m.sog_tenth_kn));
    }
    j.field("accuracy", m.position_accuracy)
        .field("lon", degrees(m.lon_ten_thousandth_min))
        .field("lat", degrees(m.lat_ten_thousandth_min))
        .field("course", tenths(m.cog_tenth_deg))
        .field("heading", m.heading_deg)
        .field("second", m.utc_second)
        .field("maneuver", m.maneuver)
        .field("raim", m.raim)
        .field("radio", m.radio_status);
    put_dropped(j, dropped);
    j.close();
}

void message_json(json::Writer& out, const ais::StaticVoyageData& m, const std::string& device,
                  const codec::FieldDrops& dropped) {
    ObjectWriter j = header_json(out, m.header, device);
    j.field("imo", m.imo)
        .field("ais_version", m.ais_version)
        .field("callsign", m.callsign)
        .field("shipname", m.name);
    put_ship_type(j, m.ship_type);
    put_dimensions(j, m.dimensions);
    put_epfd(j, m.epfd);
    char eta[20];  // "%02u-%02uT%02u:%02uZ"
    char* p = two_digits(eta, m.eta_month);
    *p++ = '-';
    p = two_digits(p, m.eta_day);
    *p++ = 'T';
    p = two_digits(p, m.eta_hour);
    *p++ = ':';
    p = two_digits(p, m.eta_minute);
    *p++ = 'Z';
    j.field("eta", std::string_view{eta, static_cast<std::size_t>(p - eta)})
        .field("draught", tenths(m.draught_tenth_m))
        .field("destination", m.destination)
        .field("dte", m.dte ? 1 : 0);
    put_dropped(j, dropped);
    j.close();
}

template <class M>
void class_b_position(ObjectWriter& j, const M& m) {
    j.field("reserved", m.reserved)
        .field("speed", tenths(m.sog_tenth_kn))
        .field("accuracy", m.position_accuracy)
        .field("lon", degrees(m.lon_ten_thousandth_min))
        .field("lat", degrees(m.lat_ten_thousandth_min))
        .field("course", tenths(m.cog_tenth_deg))
        .field("heading", m.heading_deg)
        .field("second", m.utc_second)
        .field("regional", m.regional);
}

void message_json(json::Writer& out, const ais::PositionReportB& m, const std::string& device,
                  const codec::FieldDrops& dropped) {
    ObjectWriter j = header_json(out, m.header, device);
    class_b_position(j, m);
    j.field("cs", m.cs_unit)
        .field("display", m.display)
        .field("dsc", m.dsc)
        .field("band", m.band)
        .field("msg22", m.accepts_message_22)
        .field("raim", m.raim)  // gpsd 3.22 prints no "assigned" for type 18
        .field("radio", m.radio_status);
    put_dropped(j, dropped);
    j.close();
}

void message_json(json::Writer& out, const ais::ExtendedReportB& m, const std::string& device,
                  const codec::FieldDrops& dropped) {
    ObjectWriter j = header_json(out, m.header, device);
    class_b_position(j, m);
    j.field("shipname", m.name);
    put_ship_type(j, m.ship_type);
    put_dimensions(j, m.dimensions);
    put_epfd(j, m.epfd);
    j.field("raim", m.raim).field("dte", m.dte ? 1 : 0).field("assigned", m.assigned);
    put_dropped(j, dropped);
    j.close();
}

void static_data(json::Writer& out, const ais::StaticDataB& m, const std::string& name,
                 const std::string& device, const codec::FieldDrops& dropped) {
    ObjectWriter j = header_json(out, m.header, device);
    j.field("shipname", name);
    put_ship_type(j, m.ship_type);
    j.field("vendorid", m.vendor_id)
        .field("model", m.unit_model)
        .field("serial", m.serial_number)
        .field("callsign", m.callsign);
    if (m.mothership_mmsi) {
        j.field("mothership_mmsi", *m.mothership_mmsi);
    } else {
        put_dimensions(j, m.dimensions);
    }
    put_dropped(j, dropped);
    j.close();
}

template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

std::string_view nav_status_text(unsigned status) noexcept {
    static constexpr std::string_view texts[16] = {"Under way using engine",
                                                   "At anchor",
                                                   "Not under command",
                                                   "Restricted manoeuverability",
                                                   "Constrained by her draught",
                                                   "Moored",
                                                   "Aground",
                                                   "Engaged in fishing",
                                                   "Under way sailing",
                                                   "Reserved for HSC",
                                                   "Reserved for WIG",
                                                   "Reserved",
                                                   "Reserved",
                                                   "Reserved",
                                                   "Reserved",
                                                   "Not defined"};
    return status < 16 ? texts[status] : "Not defined";
}

std::string_view ship_type_text(unsigned ship_type) noexcept {
    // 20..29 and 40..99 come in decades: a kind, then "all ships of this type", hazardous
    // categories A..D, four reserved codes and "no additional information" (only gpsd's WIG
    // decade has no such last entry, and its Other Type decade writes it in lower case).
    static constexpr std::string_view specific[] = {
        "Fishing",
        "Towing",
        "Towing: length exceeds 200m or breadth exceeds 25m",
        "Dredging or underwater ops",
        "Diving ops",
        "Military ops",
        "Sailing",
        "Pleasure Craft",
        "Reserved",
        "Reserved"};
    static constexpr std::string_view special[] = {"Pilot Vessel",
                                                   "Search and Rescue vessel",
                                                   "Tug",
                                                   "Port Tender",
                                                   "Anti-pollution equipment",
                                                   "Law Enforcement",
                                                   "Spare - Local Vessel",
                                                   "Spare - Local Vessel",
                                                   "Medical Transport",
                                                   "Ship according to RR Resolution No. 18"};
    static constexpr std::string_view wig[] = {"Wing in ground (WIG) - all ships of this type",
                                               "Wing in ground (WIG) - Hazardous category A",
                                               "Wing in ground (WIG) - Hazardous category B",
                                               "Wing in ground (WIG) - Hazardous category C",
                                               "Wing in ground (WIG) - Hazardous category D",
                                               "Wing in ground (WIG) - Reserved for future use",
                                               "Wing in ground (WIG) - Reserved for future use",
                                               "Wing in ground (WIG) - Reserved for future use",
                                               "Wing in ground (WIG) - Reserved for future use",
                                               "Wing in ground (WIG) - Reserved for future use"};
#define WAKE_DECADE(kind, last)                                                   \
    {                                                                             \
        kind " - all ships of this type", kind " - Hazardous category A",         \
            kind " - Hazardous category B", kind " - Hazardous category C",       \
            kind " - Hazardous category D", kind " - Reserved for future use",    \
            kind " - Reserved for future use", kind " - Reserved for future use", \
            kind " - Reserved for future use", kind " - " last                    \
    }
    static constexpr std::string_view decades[][10] = {
        WAKE_DECADE("High speed craft (HSC)", "No additional information"),
        WAKE_DECADE("Passenger", "No additional information"),
        WAKE_DECADE("Cargo", "No additional information"),
        WAKE_DECADE("Tanker", "No additional information"),
        WAKE_DECADE("Other Type", "no additional information"),
    };
#undef WAKE_DECADE
    if (ship_type == 0) return "Not available";
    if (ship_type < 20) return "Reserved for future use";
    if (ship_type < 30) return wig[ship_type - 20];
    if (ship_type < 40) return specific[ship_type - 30];
    if (ship_type < 50) return decades[0][ship_type - 40];
    if (ship_type < 60) return special[ship_type - 50];
    if (ship_type < 100) return decades[ship_type / 10 - 5][ship_type % 10];
    return "INVALID SHIP TYPE";
}

std::string_view epfd_text(unsigned epfd) noexcept {
    static constexpr std::string_view texts[9] = {"Undefined",
                                                  "GPS",
                                                  "GLONASS",
                                                  "Combined GPS/GLONASS",
                                                  "Loran-C",
                                                  "Chayka",
                                                  "Integrated navigation system",
                                                  "Surveyed",
                                                  "Galileo"};
    return epfd < 9 ? texts[epfd] : "INVALID EPFD";
}

bool AisPrinter::print(const ais::Decoded& decoded, json::Writer& out) {
    // The fields waked would drop from this message (heading 360..510, a course past 360°, a
    // position past the poles), the only thing taken from the observation.
    // Only position reports drop fields, so only they are made into observations here.
    codec::FieldDrops dropped;
    if (std::holds_alternative<ais::PositionReportA>(decoded.message) ||
        std::holds_alternative<ais::PositionReportB>(decoded.message) ||
        std::holds_alternative<ais::ExtendedReportB>(decoded.message)) {
        if (const auto o = ais::to_observation(decoded)) dropped = o->dropped;
    }
    ChannelNames& names = names_[decoded.channel == 'B' || decoded.channel == '2' ? 1 : 0];
    return std::visit(Overloaded{
                          // Types 1-3, 5, 18, 19: one object each.
                          [&](const auto& m) {
                              message_json(out, m, device_, dropped);
                              return true;
                          },
                          [&](const ais::StaticDataA& m) {
                              names.slots[names.next] = {m.header.mmsi, m.name, true};
                              names.next = (names.next + 1) % names_per_channel;
                              return false;
                          },
                          [&](const ais::StaticDataB& m) {
                              for (PendingName& slot : names.slots) {
                                  if (slot.used && slot.mmsi == m.header.mmsi) {
                                      slot.used = false;
                                      static_data(out, m, slot.name, device_, dropped);
                                      return true;
                                  }
                              }
                              return false;
                          },
                          [&](const ais::OtherMessage& m) {
                              ObjectWriter j = header_json(out, m.header, device_);
                              put_dropped(j, dropped);
                              j.close();
                              return true;
                          },
                      },
                      decoded.message);
}

void write_nmea_json(json::Writer& out, const codec::Observation& o, std::string_view tag_source) {
    ObjectWriter j{out};
    j.field("class", "NMEA").field("talker", o.talker).field("sentence", o.sentence);
    const auto put = [&j](std::string_view key, const auto& value) {
        if (value) j.field(key, *value);
    };
    put("lat_deg", o.lat_deg);
    put("lon_deg", o.lon_deg);
    put("heading_true_deg", o.heading_true_deg);
    put("heading_magnetic_deg", o.heading_magnetic_deg);
    put("magnetic_variation_deg", o.magnetic_variation_deg);
    put("cog_true_deg", o.cog_true_deg);
    put("sog_kn", o.sog_kn);
    put("stw_kn", o.stw_kn);
    put("rot_deg_per_min", o.rot_deg_per_min);
    put("utc_time_s_of_day", o.utc_time_s_of_day);
    put("utc_date_yyyymmdd", o.utc_date_yyyymmdd);
    if (!tag_source.empty()) {
        j.field("tag_source", tag_source);
    } else {
        put("tag_source", o.tag_source);
    }
    put_dropped(j, o.dropped);
    j.close();
}

void write_n2k_json(json::Writer& out, const codec::n2k::CanId& id,
                    std::optional<double> timestamp_s, const std::vector<codec::n2k::Field>& fields,
                    const codec::FieldDrops& dropped) {
    ObjectWriter j{out};
    j.field("pgn", id.pgn)
        .field("prio", id.priority)
        .field("src", id.source)
        .field("dst", id.destination);
    if (timestamp_s) j.field("timestamp", *timestamp_s);
    j.field("description", codec::n2k::pgn_description(id.pgn));
    // Each PGN's decoder names a field once, so they go out in its order as they come.
    ObjectWriter f = j.object("fields");
    for (const codec::n2k::Field& field : fields) {
        std::visit([&](const auto& v) { f.field(field.name, v); }, field.value);
    }
    f.close();
    put_dropped(j, dropped);
    j.close();
}

void write_error_json(json::Writer& out, codec::Error error, std::uint64_t line_number) {
    ObjectWriter{out}
        .field("class", "ERROR")
        .field("reason", codec::error_name(error))
        .field("line", line_number)
        .close();
}

}  // namespace wake::decode
