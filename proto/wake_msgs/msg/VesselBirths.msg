# One vessel at one tick: where it was and the particles it bore then, an entry of Births
# (DDS type wake_msgs::msg::dds_::VesselBirths_). proto/wake/v1/wake.idl is the authority on
# every field; the particle layout is proto/wake/v1/stream.proto's.
string key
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
bool continues
uint8 encoding
float32 resolution_m
uint8[] run_emitters
uint32[] run_counts
uint8[] particles
