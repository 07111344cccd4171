# A ship's state as a host simulator publishes it for waked's dds:// source: DDS topic
# rt/wake/ship_state (ROS 2 /wake/ship_state), type wake_msgs::msg::dds_::ShipState_. Keyed by
# `key` in proto/wake/v1/wake.idl, which is the authority on every field; each has_* says
# whether the fields after it hold.
string key
bool has_mmsi
uint32 mmsi
bool has_name
string name
bool has_position
float64 lat_deg
float64 lon_deg
bool has_heading
float64 heading_deg
bool has_speed
float64 speed_kn
bool has_course
float64 cog_deg
bool has_sog
float64 sog_kn
bool has_rate_of_turn
float64 rate_of_turn_deg_min
bool has_size
float64 length_m
float64 beam_m
bool has_time
float64 unix_time_s
