// mpu9250_node: MPU-9250 + AK8963 over Linux i2c-dev ("sim": simulated register map).
#include <ros/ros.h>

#include "quadruped_attitude/mpu9250_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "mpu9250_node");
  // roscpp shuts down (logging included) with its last NodeHandle: keep one so the FATAL below prints.
  ros::NodeHandle keep_alive;
  try
  {
    quadruped_attitude::Mpu9250Ros node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  }
  catch (const std::exception& e)  // bad parameters only; device errors are diagnostics
  {
    ROS_FATAL("mpu9250_node: %s", e.what());
    return 1;
  }
  return 0;
}
