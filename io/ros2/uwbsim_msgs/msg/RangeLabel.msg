# The simulator's label of one anchor's range at one tick (uwbsim generate --format mcap).

# Propagation conditions, the values of uwbsim's core::Condition.
uint8 UNKNOWN=0
uint8 LOS=1
uint8 NLOS_SOFT=2
uint8 NLOS_HARD=3

uint8 anchor_id       # the anchor's LinkTrack node id, 0..255
bool los              # true when condition is LOS
uint8 condition       # one of the constants above
float64 range_m       # the range the module reported, metres (the tick's LinktrackNode2 dis)
float64 true_range_m  # the true tag-anchor distance, metres
