# Every range label of one tick: one per anchor heard, as in the tick's LinktrackNodeframe2.
# header.stamp is the tick time; header.frame_id is "map".
std_msgs/Header header
RangeLabel[] labels
