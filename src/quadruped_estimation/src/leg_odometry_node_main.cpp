// leg_odometry_node: the LegOdometryNode class as a stand-alone process (the same class is the nodelet).
#include "leg_odometry_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "leg_odometry_node");
  try
  {
    quadruped_estimation::LegOdometryNode node(ros::NodeHandle(), ros::NodeHandle("~"), ros::this_node::getName());
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
