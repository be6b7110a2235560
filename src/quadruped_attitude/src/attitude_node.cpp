// attitude_node: the AttitudeRos wrapper in its own process (the nodelet uses the same class).
#include <ros/ros.h>

#include "quadruped_attitude/attitude_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "attitude_node");
  // roscpp shuts down (logging included) with its last NodeHandle: keep one so the FATAL below prints.
  ros::NodeHandle keep_alive;
  try
  {
    quadruped_attitude::AttitudeRos node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("attitude_node: %s", e.what());
    return 1;
  }
  return 0;
}
