// ik_node: the IkRos class as a stand-alone process (the same class is the IkNodelet).
#include "quadruped_ik/ik_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "ik_node");
  // roscpp shuts down (logging included) with its last NodeHandle: keep one so the FATAL below prints.
  ros::NodeHandle keep_alive;
  try
  {
    quadruped_ik::IkRos node(ros::NodeHandle(), ros::NodeHandle("~"), ros::this_node::getName());
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
