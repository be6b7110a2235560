cmake_minimum_required(VERSION 3.10)
project(quadruped_bringup)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/rosinstall.test)
endif()
