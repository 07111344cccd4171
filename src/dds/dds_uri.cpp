// dds:// URIs; see dds_uri.hpp.
#include "dds/dds_uri.hpp"

#include <arpa/inet.h>

#include <charconv>

#include "uri/uri.hpp"

namespace wake::dds {

namespace {

constexpr std::string_view form = "dds://DOMAIN[?partition=NAME&interface=ADDR&peer=ADDR]";

common::SetupError problem(const std::string& what) {
    return common::SetupError{std::string{form} + ": " + what};
}

bool is_ipv4(const std::string& s, std::uint32_t& host_order) {
    in_addr a{};
    if (inet_pton(AF_INET, s.c_str(), &a) != 1) return false;
    host_order = ntohl(a.s_addr);
    return true;
}

}  // namespace

common::SetupResult<DdsUri> parse_dds_uri(std::string_view text) {
    auto parsed = uri::parse(text);
    if (!parsed) return problem(parsed.error().message);
    const uri::Uri& u = *parsed;
    if (u.scheme != "dds") return problem("not a dds:// URI");
    if (!u.has_authority || u.host.empty()) return problem("missing the domain after dds://");
    if (u.has_port) return problem("a domain has no port");
    DdsUri out;
    out.text = std::string{text};
    const char* end = u.host.data() + u.host.size();
    const auto [p, ec] = std::from_chars(u.host.data(), end, out.domain);
    if (ec != std::errc{} || p != end || out.domain > max_domain) {
        return problem("domain " + uri::quoted(u.host) + " is not a number 0.." +
                       std::to_string(max_domain));
    }
    bool multicast_given = false;
    for (const auto& [key, value] : u.query) {
        std::uint32_t addr = 0;
        if (key == "partition") {
            // DDS partitions match by fnmatch patterns: a name with * ? [ would be one.
            if (value.empty() || value.find_first_of("*?[]\\") != std::string::npos ||
                value.size() > 255) {
                return problem("partition " + uri::quoted(value) +
                               " must be a plain name of 1 to 255 characters");
            }
            out.partition = value;
        } else if (key == "interface" || key == "peer") {
            if (!is_ipv4(value, addr)) {
                return problem(key + " " + uri::quoted(value) + " is not an IPv4 address");
            }
            (key == "interface" ? out.interfaces : out.peers).push_back(value);
        } else if (key == "multicast") {
            multicast_given = true;
            if (value == "off") {
                out.multicast.clear();
            } else if (!is_ipv4(value, addr) || (addr >> 28U) != 0xEU) {
                return problem("multicast " + uri::quoted(value) +
                               " is neither off nor an IPv4 multicast group (224.0.0.0/4)");
            } else {
                out.multicast = value;
            }
        } else if (key == "lease") {
            const char* value_end = value.data() + value.size();
            double v = 0.0;
            const auto read = std::from_chars(value.data(), value_end, v);
            if (read.ec != std::errc{} || read.ptr != value_end || !(v >= 0.01 && v <= 3600.0)) {
                return problem("lease " + uri::quoted(value) + " is not 0.01..3600 seconds");
            }
            out.lease_s = v;
        } else {
            return problem("unknown key " + uri::quoted(key) +
                           " (partition, interface, peer, multicast, lease)");
        }
    }
    if (!multicast_given && !out.interfaces.empty()) {
        out.multicast = std::string{default_multicast_group};
    }
    return out;
}

common::SetupResult<> check_dds_uri(std::string_view text) {
    auto parsed = parse_dds_uri(text);
    if (!parsed) return parsed.error();
    return {};
}

}  // namespace wake::dds
