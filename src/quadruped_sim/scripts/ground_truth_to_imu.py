#!/usr/bin/env python3
"""Relay the simulator's true attitude (/sim/ground_truth, frame world) to /imu/data.

Stands in for the attitude filter when debugging the gait in the simulator (sim.launch imu_from_truth:=true):
orientation only (covariance small), angular velocity from the true twist, no linear acceleration.
"""
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu


class Relay:
    def __init__(self):
        self.pub = rospy.Publisher("imu/data", Imu, queue_size=10)
        self.frame = rospy.get_param("~frame_id", "imu_link")
        rospy.Subscriber("sim/ground_truth", Odometry, self.callback, queue_size=10, tcp_nodelay=True)

    def callback(self, msg):
        imu = Imu()
        imu.header.stamp = msg.header.stamp
        imu.header.frame_id = self.frame
        imu.orientation = msg.pose.pose.orientation
        imu.orientation_covariance = [1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-6]
        imu.angular_velocity = msg.twist.twist.angular
        imu.angular_velocity_covariance = [1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-6]
        imu.linear_acceleration_covariance[0] = -1.0  # not provided
        self.pub.publish(imu)


if __name__ == "__main__":
    rospy.init_node("ground_truth_to_imu")
    Relay()
    rospy.spin()
