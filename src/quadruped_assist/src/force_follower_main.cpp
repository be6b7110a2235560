// force_follower: the ForceFollowerRos class as a stand-alone process (the same class is the ForceFollowerNodelet).
#include "force_follower_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "force_follower");
  try
  {
    quadruped_assist::ForceFollowerRos node(ros::NodeHandle(), ros::NodeHandle("~"), ros::this_node::getName());
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
