# A shard's tick, in `parts` samples: every vessel it publishes, with its births. DDS topic
# rt/wake/births (ROS 2 /wake/births), type wake_msgs::msg::dds_::Births_, best-effort. Keyed
# by `shard` in proto/wake/v1/wake.idl, which is the authority on every field.
string shard
uint64 clock_id
uint64 tick
float64 time_s
float64 step_s
float64 origin_lat_deg
float64 origin_lon_deg
uint16 part
uint16 parts
VesselBirths[] vessels
