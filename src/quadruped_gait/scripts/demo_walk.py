#!/usr/bin/env python3
"""Scripted demo: stand, then walk forward, turn left, sideways, back, turn right, and stop.

Each step is (duration [s], vx [m/s], vy [m/s], wz [rad/s]); override with the ~script parameter (list of
[duration, vx, vy, wz]). ~repeat: loop forever. The script is sent ahead of time as stamped commands
(cmd_vel_stamped, sim time; quadruped_gait.trial), so every step starts at a defined cycle.
"""
import rospy
from quadruped_gait.trial import Late, TooLate, TrialDriver, TrialError

DEFAULT_SCRIPT = [
    [3.0, 0.0, 0.0, 0.0],
    [6.0, 0.15, 0.0, 0.0],
    [4.0, 0.0, 0.0, 0.5],
    [4.0, 0.0, 0.05, 0.0],
    [4.0, -0.1, 0.0, 0.0],
    [4.0, 0.1, 0.0, -0.4],
    [3.0, 0.0, 0.0, 0.0],
]
LEAD = 1.0  # [s, sim] the script starts this long after it is sent


def main():
    rospy.init_node("demo_walk")
    script = [tuple(float(x) for x in step) for step in rospy.get_param("~script", DEFAULT_SCRIPT)]
    repeat = rospy.get_param("~repeat", False)
    driver = TrialDriver(wall_timeout=600.0)
    driver.wait_for_stack()
    start = driver.now() + LEAD
    while not rospy.is_shutdown():
        rospy.loginfo("demo_walk: script of %d steps from t = %.2f s", len(script), start)
        try:
            end = driver.send_profile(script, start, lead=0.2)
        except Late as e:
            # Scheduled, a few commands one cycle late: a demo goes on (sending it again would run it twice).
            rospy.logwarn("demo_walk: %s", e)
            end = start + sum(step[0] for step in script)
        except TooLate:
            start = driver.now() + LEAD  # this process was slow (a loaded machine): start a little later
            continue
        if not repeat:
            break
        # Send the next round before this one ends.
        driver.wait_until(end - LEAD)
        start = end
    driver.wait_until(end)
    rospy.loginfo("demo_walk: done (the gait stops and stands)")


if __name__ == "__main__":
    try:
        main()
    except (rospy.ROSInterruptException, TrialError) as e:
        rospy.logwarn("demo_walk: %s", e)
