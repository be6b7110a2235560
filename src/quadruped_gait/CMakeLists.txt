cmake_minimum_required(VERSION 3.10)
project(quadruped_gait)

find_package(catkin REQUIRED COMPONENTS diagnostic_updater dynamic_reconfigure geometry_msgs nav_msgs nodelet
                                        pluginlib quadruped_common quadruped_ik quadruped_msgs roscpp roslib
                                        sensor_msgs std_msgs std_srvs tf2_ros visualization_msgs)
find_package(Eigen3 REQUIRED)

catkin_python_setup()  # src/quadruped_gait: the trial driver helper

generate_dynamic_reconfigure_options(cfg/Gait.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS diagnostic_updater dynamic_reconfigure geometry_msgs nav_msgs nodelet quadruped_common quadruped_ik
                 quadruped_msgs roscpp sensor_msgs std_msgs std_srvs tf2_ros visualization_msgs
  DEPENDS EIGEN3
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS})

# ROS-free core (gtest without a master).
add_library(${PROJECT_NAME}_core src/command_filter.cpp src/command_schedule.cpp src/foot_trajectory.cpp
                                 src/gait_controller.cpp src/heading.cpp src/phase_generator.cpp src/posture.cpp
                                 src/speed_tracker.cpp)
target_compile_features(${PROJECT_NAME}_core PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra -Werror)
target_link_libraries(${PROJECT_NAME}_core ${quadruped_common_LIBRARIES})

# ROS wrapper, shared by the node and the nodelet.
add_library(${PROJECT_NAME}_ros src/gait_ros.cpp)
target_compile_options(${PROJECT_NAME}_ros PRIVATE -Wall -Wextra -Werror)
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})

add_executable(gait_node src/gait_node.cpp)
target_compile_options(gait_node PRIVATE -Wall -Wextra -Werror)
add_dependencies(gait_node ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})
target_link_libraries(gait_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_library(${PROJECT_NAME}_nodelet src/gait_nodelet.cpp)
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE -Wall -Wextra -Werror)
add_dependencies(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

# Benchmark: a normal program that prints figures (not run by the tests).
add_executable(gait_benchmark bench/gait_benchmark.cpp)
add_dependencies(gait_benchmark ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})
target_compile_options(gait_benchmark PRIVATE -Wall -Wextra -Werror)
target_link_libraries(gait_benchmark ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS gait_benchmark gait_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/demo_walk.py scripts/teleop_key.py
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_gait_core test/test_main.cpp test/test_command_heading.cpp test/test_command_schedule.cpp
                   test/test_foot_trajectory.cpp test/test_gait_controller.cpp test/test_phase_generator.cpp
                   test/test_posture.cpp test/test_touchdown.cpp test/test_speed_tracker.cpp)
  target_compile_options(test_gait_core PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(test_gait_core ${PROJECT_NAME}_core)
endif()
