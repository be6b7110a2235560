#!/usr/bin/env python3
"""Keyboard teleop for /cmd_vel: w/s forward/back, a/d sideways, q/e turn, space stop, x quit.

Each key press changes the command by one increment; the command is re-sent at 10 Hz so that the
gait's /cmd_vel timeout does not stop the robot while a command is held.
"""
import select
import sys
import termios
import tty

import rospy
from geometry_msgs.msg import Twist

KEYS = {"w": (1, 0, 0), "s": (-1, 0, 0), "a": (0, 1, 0), "d": (0, -1, 0), "q": (0, 0, 1), "e": (0, 0, -1)}


def main():
    rospy.init_node("teleop_key")
    step_v = rospy.get_param("~linear_step", 0.05)  # [m/s] per key press
    step_w = rospy.get_param("~angular_step", 0.25)  # [rad/s] per key press
    pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
    cmd = [0.0, 0.0, 0.0]
    print(__doc__)
    settings = termios.tcgetattr(sys.stdin)
    try:
        tty.setcbreak(sys.stdin.fileno())
        while not rospy.is_shutdown():
            if select.select([sys.stdin], [], [], 0.1)[0]:
                key = sys.stdin.read(1)
                if key == "x":
                    break
                if key == " ":
                    cmd = [0.0, 0.0, 0.0]
                elif key in KEYS:
                    dx, dy, dw = KEYS[key]
                    cmd = [cmd[0] + dx * step_v, cmd[1] + dy * step_v, cmd[2] + dw * step_w]
                print("\rvx %+.2f vy %+.2f wz %+.2f   " % tuple(cmd), end="", flush=True)
            msg = Twist()
            msg.linear.x, msg.linear.y, msg.angular.z = cmd
            pub.publish(msg)
    finally:
        termios.tcsetattr(sys.stdin, termios.TCSADRAIN, settings)
        pub.publish(Twist())


if __name__ == "__main__":
    main()
