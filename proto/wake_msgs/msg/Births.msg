# One vessel's particles born at one tick: DDS topic rt/wake/births (ROS 2 /wake/births), type
# wake_msgs::msg::dds_::Births_, best-effort. Keyed by `key` in proto/wake/v1/wake.idl, which
# is the authority on every field; the particle layout is proto/wake/v1/stream.proto's.
string key
uint64 clock_id
uint64 tick
float64 time_s
float64 step_s
bool continues
uint8 encoding
float32 resolution_m
uint8[] run_emitters
uint32[] run_counts
uint8[] particles
