// The ROS 2 interface files (proto/wake_msgs/msg/*.msg) describe the DDS types of
// proto/wake/v1/wake.idl member for member: the same names in the same order, each .msg type
// the one ROS 2 maps to the IDL's (rosidl_generator_dds_idl: uint8 → octet, float64 → double,
// T[] → sequence<T>, …), so that a ROS 2 node built from them reads and writes the same CDR.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using Members = std::vector<std::pair<std::string, std::string>>;  // (type, name)

std::string read(const std::string& path) {
    std::ifstream in{path};
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The members of struct `name` in the IDL, comments and annotations dropped.
Members idl_members(const std::string& idl, const std::string& name) {
    const std::string text = std::regex_replace(idl, std::regex{"//[^\n]*"}, "");
    const auto start = text.find("struct " + name + " {");
    EXPECT_NE(start, std::string::npos) << name;
    if (start == std::string::npos) return {};
    const auto end = text.find("};", start);
    std::istringstream body{
        text.substr(text.find('{', start) + 1, end - text.find('{', start) - 1)};
    Members out;
    std::string member;
    while (std::getline(body, member, ';')) {
        member = std::regex_replace(member, std::regex{"@key"}, "");
        member = std::regex_replace(member, std::regex{R"(^\s+|\s+$)"}, "");
        member = std::regex_replace(member, std::regex{R"(\s+)"}, " ");
        if (member.empty()) continue;
        const auto space = member.rfind(' ');
        out.emplace_back(member.substr(0, space), member.substr(space + 1));
    }
    return out;
}

std::string idl_type_of(const std::string& msg_type) {
    static const std::map<std::string, std::string> scalars = {
        {"string", "string"},         {"bool", "boolean"},         {"uint8", "octet"},
        {"uint16", "unsigned short"}, {"uint32", "unsigned long"}, {"uint64", "unsigned long long"},
        {"float32", "float"},         {"float64", "double"}};
    if (msg_type.ends_with("[]")) {
        return "sequence<" + idl_type_of(msg_type.substr(0, msg_type.size() - 2)) + ">";
    }
    const auto it = scalars.find(msg_type);
    if (it != scalars.end()) return it->second;
    // A message of the same package, M: the DDS type M_ beside it.
    if (!msg_type.empty() && std::isupper(static_cast<unsigned char>(msg_type[0])) != 0) {
        return msg_type + "_";
    }
    return "?" + msg_type;
}

Members msg_members(const std::string& msg) {
    std::istringstream in{msg};
    std::string line;
    Members out;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto space = line.find(' ');
        out.emplace_back(idl_type_of(line.substr(0, space)), line.substr(space + 1));
    }
    return out;
}

TEST(DdsInterfaceFiles, MsgFilesMatchTheIdl) {
    const std::string src = WAKE_SOURCE_DIR;
    const std::string idl = read(src + "/proto/wake/v1/wake.idl");
    ASSERT_FALSE(idl.empty());
    EXPECT_NE(idl.find("module wake_msgs {\nmodule msg {\nmodule dds_ {"), std::string::npos)
        << "ROS 2's DDS name of a message: wake_msgs::msg::dds_::M_";
    for (const char* m : {"FleetState", "VesselBirths", "Births", "LiveSet", "ShipState"}) {
        SCOPED_TRACE(m);
        const Members want = idl_members(idl, std::string{m} + "_");
        const Members got = msg_members(read(src + "/proto/wake_msgs/msg/" + m + ".msg"));
        ASSERT_FALSE(want.empty());
        EXPECT_EQ(got, want);
    }
}

}  // namespace
