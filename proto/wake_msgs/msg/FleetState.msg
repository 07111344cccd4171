# One vessel's record in waked's fleet, as of one tick: DDS topic rt/wake/fleet (ROS 2 topic /wake/fleet),
# type wake_msgs::msg::dds_::FleetState_. Keyed by `key` in proto/wake/v1/wake.idl, which is
# the authority on every field; units and frames as there.
string key
string shard
uint64 clock_id
uint64 tick
float64 time_s
float64 step_s
float64 origin_lat_deg
float64 origin_lon_deg
uint32 mmsi
string name
bool has_position
float64 lat_deg
float64 lon_deg
float64 east_m
float64 north_m
bool has_heading
float64 heading_deg
bool has_speed
float64 speed_kn
float64 length_m
float64 beam_m
float64 age_s
bool stale
bool emitting
bool position_is_antenna
string[] sources
