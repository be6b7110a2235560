#!/usr/bin/env python3
"""Scripted demo: stand, then walk forward, turn left, sideways, back, turn right, and stop.

Publishes /cmd_vel at 20 Hz (sim time). Each step is (duration [s], vx [m/s], vy [m/s], wz [rad/s]);
override with the ~script parameter (list of [duration, vx, vy, wz]). ~repeat: loop forever.
"""
import rospy
from geometry_msgs.msg import Twist

DEFAULT_SCRIPT = [
    [3.0, 0.0, 0.0, 0.0],
    [6.0, 0.15, 0.0, 0.0],
    [4.0, 0.0, 0.0, 0.5],
    [4.0, 0.0, 0.05, 0.0],
    [4.0, -0.1, 0.0, 0.0],
    [4.0, 0.1, 0.0, -0.4],
    [3.0, 0.0, 0.0, 0.0],
]


def main():
    rospy.init_node("demo_walk")
    script = rospy.get_param("~script", DEFAULT_SCRIPT)
    repeat = rospy.get_param("~repeat", False)
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    while not rospy.is_shutdown() and rospy.Time.now().is_zero():
        rospy.sleep(0.05)  # wait for /clock
    rate = rospy.Rate(20.0)
    while not rospy.is_shutdown():
        for duration, vx, vy, wz in script:
            rospy.loginfo("demo_walk: %.1f s of vx %.2f vy %.2f wz %.2f", duration, vx, vy, wz)
            end = rospy.Time.now() + rospy.Duration(duration)
            msg = Twist()
            msg.linear.x, msg.linear.y, msg.angular.z = vx, vy, wz
            while not rospy.is_shutdown() and rospy.Time.now() < end:
                pub.publish(msg)
                rate.sleep()
        if not repeat:
            break
    rospy.loginfo("demo_walk: done (the gait stops and stands after the /cmd_vel timeout)")


if __name__ == "__main__":
    try:
        main()
    except rospy.ROSInterruptException:
        pass
