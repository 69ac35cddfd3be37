# Predicted sound levels at all virtual microphones of the scene over one window.

# stamp: end of the averaging window, in simulated time (ROS time in live runs).
# frame_id: frame of the microphone positions.
std_msgs/Header header

# Length of the averaging window that ends at header.stamp [s].
float64 window_duration

# One entry per microphone, in the order the scene lists them.
SoundLevel[] levels
