# Foot position targets of the four legs for one control cycle (gait_node -> ik_node).
# Laid out like sensor_msgs/JointState: one array entry per leg, all arrays the same length.
Header header                      # stamp: the stamp of the /joint_states this answers; frame_id: base_link
string[] name                      # fr, fl, br, bl
geometry_msgs/Point[] position     # foot target in base_link [m] (centre of the foot sphere)
bool[] in_stance                   # true while the leg is in stance
float64[] phase                    # phi_i in [0, 1)
