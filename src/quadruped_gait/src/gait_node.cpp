#include <ros/ros.h>

#include "quadruped_gait/gait_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "gait_node");
  // roscpp shuts down (logging included) with its last NodeHandle: keep one so the FATAL below prints.
  ros::NodeHandle keep_alive;
  try
  {
    quadruped_gait::GaitRos node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("gait_node: %s", e.what());
    return 1;
  }
  return 0;
}
