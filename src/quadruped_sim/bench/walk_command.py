#!/usr/bin/env python3
"""Benchmark helper: /cmd_vel of vx [m/s] (argument, default 0.1) at 20 Hz of sim time, after 2 s standing."""
import rospy
from geometry_msgs.msg import Twist


def main():
    rospy.init_node("walk_command")
    argv = rospy.myargv()
    cmd = Twist()
    cmd.linear.x = float(argv[1]) if len(argv) > 1 else 0.1
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    rospy.sleep(2.0)
    rate = rospy.Rate(20.0)
    while not rospy.is_shutdown():
        pub.publish(cmd)
        rate.sleep()


if __name__ == "__main__":
    try:
        main()
    except rospy.ROSInterruptException:
        pass
