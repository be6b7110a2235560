cmake_minimum_required(VERSION 3.10)
project(quadruped_estimation)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater geometry_msgs kdl_parser nav_msgs nodelet
                                        pluginlib quadruped_common quadruped_ik quadruped_msgs roscpp sensor_msgs
                                        tf2_ros urdf)
find_package(Eigen3 REQUIRED)
find_package(orocos_kdl REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater geometry_msgs kdl_parser nav_msgs nodelet quadruped_common
                 quadruped_ik quadruped_msgs roscpp sensor_msgs tf2_ros urdf
  DEPENDS EIGEN3 orocos_kdl)

set(warnings -Wall -Wextra -Werror)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})

# ROS-free core: leg velocity from FK/Jacobian (KDL), Kalman filter, slip gating.
add_library(${PROJECT_NAME}_core src/leg_odometry.cpp)
target_compile_features(${PROJECT_NAME}_core PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_core ${catkin_LIBRARIES} ${orocos_kdl_LIBRARIES})
add_dependencies(${PROJECT_NAME}_core ${catkin_EXPORTED_TARGETS})

# ROS wrapper (one class) as a nodelet library; leg_odometry_node is a small main around the same class.
add_library(${PROJECT_NAME}_nodelet src/leg_odometry_node.cpp src/leg_odometry_nodelet.cpp)
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})

add_executable(leg_odometry_node src/leg_odometry_node_main.cpp)
target_compile_options(leg_odometry_node PRIVATE ${warnings})
target_link_libraries(leg_odometry_node ${PROJECT_NAME}_nodelet ${catkin_LIBRARIES})

# Benchmark (not a test): filter cost per control cycle.
add_executable(leg_odometry_benchmark bench/leg_odometry_benchmark.cpp)
target_compile_options(leg_odometry_benchmark PRIVATE ${warnings})
target_link_libraries(leg_odometry_benchmark ${PROJECT_NAME}_core)

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS leg_odometry_benchmark leg_odometry_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS test/test_leg_odometry_node.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(quadruped_description REQUIRED)
  find_package(rostest REQUIRED)
  set(urdf_path "${quadruped_description_SOURCE_PREFIX}/urdf/quadruped.urdf")
  set(stance_path "${quadruped_description_SOURCE_PREFIX}/config/nominal_stance.yaml")

  catkin_add_gtest(test_${PROJECT_NAME} test/test_leg_odometry.cpp)
  target_compile_options(test_${PROJECT_NAME} PRIVATE ${warnings})
  target_compile_definitions(test_${PROJECT_NAME} PRIVATE URDF_PATH="${urdf_path}")
  target_link_libraries(test_${PROJECT_NAME} ${PROJECT_NAME}_core)

  # The node and the nodelet on synthetic topics (no simulator).
  add_rostest(test/leg_odometry_node.test)
  add_rostest(test/leg_odometry_nodelet.test)
endif()
