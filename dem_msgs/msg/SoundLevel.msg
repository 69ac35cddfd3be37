# Sound level predicted at one virtual microphone, for comparison with a real microphone at
# the same place.
#
# The level is the equivalent continuous sound pressure level (Leq) over the window of the
# SoundLevels message that carries it, without frequency weighting (Z): impacts radiate a
# calibrated fraction of their power as sound, which spreads spherically to the microphone.
# Reference 20 uPa; in a free field this equals the intensity level re 1e-12 W/m^2.

# Name of the microphone, unique within the scene (for example "walkway_north").
string name

# Microphone position in the frame of the carrying SoundLevels header [m].
geometry_msgs/Point position

# Sound pressure level over the window [dB re 20 uPa]. -inf when no impact was heard.
float32 sound_pressure_level
