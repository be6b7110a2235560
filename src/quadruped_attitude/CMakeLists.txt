cmake_minimum_required(VERSION 3.10)
project(quadruped_attitude)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater dynamic_reconfigure nodelet pluginlib
                                        quadruped_common roscpp sensor_msgs)
find_package(Eigen3 REQUIRED)

generate_dynamic_reconfigure_options(cfg/AttitudeFilter.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME} ${PROJECT_NAME}_mpu9250 ${PROJECT_NAME}_ros
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater dynamic_reconfigure nodelet pluginlib quadruped_common roscpp
                 sensor_msgs
  DEPENDS EIGEN3
)

set(WARNINGS -Wall -Wextra -Werror)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# ROS-free cores, two libraries: the attitude filter, and the MPU-9250 driver (register protocol,
# Linux i2c-dev bus, simulated register map, calibration).
add_library(${PROJECT_NAME} src/attitude_filter.cpp)
target_compile_options(${PROJECT_NAME} PRIVATE ${WARNINGS})
target_link_libraries(${PROJECT_NAME} ${quadruped_common_LIBRARIES})
add_library(${PROJECT_NAME}_mpu9250 src/calibration.cpp src/linux_i2c.cpp src/mpu9250.cpp src/simulated_mpu9250.cpp)
target_compile_options(${PROJECT_NAME}_mpu9250 PRIVATE ${WARNINGS})

# ROS wrappers (one class each, used by the node mains and the nodelet).
add_library(${PROJECT_NAME}_ros src/attitude_ros.cpp src/mpu9250_ros.cpp)
target_compile_options(${PROJECT_NAME}_ros PRIVATE ${WARNINGS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME} ${PROJECT_NAME}_mpu9250 ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelet src/attitude_nodelet.cpp)
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE ${WARNINGS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_gencfg)

add_executable(attitude_node src/attitude_node.cpp)
target_compile_options(attitude_node PRIVATE ${WARNINGS})
target_link_libraries(attitude_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
add_dependencies(attitude_node ${PROJECT_NAME}_gencfg)

add_executable(mpu9250_node src/mpu9250_node.cpp)
target_compile_options(mpu9250_node PRIVATE ${WARNINGS})
target_link_libraries(mpu9250_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
add_dependencies(mpu9250_node ${PROJECT_NAME}_gencfg)

# Benchmark (a program that prints figures; not run by the tests).
add_executable(attitude_benchmark bench/attitude_benchmark.cpp)
target_compile_options(attitude_benchmark PRIVATE ${WARNINGS})
target_include_directories(attitude_benchmark PRIVATE test)
target_link_libraries(attitude_benchmark ${PROJECT_NAME})

catkin_install_python(PROGRAMS scripts/calibrate_imu DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_mpu9250 ${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS attitude_benchmark attitude_node mpu9250_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_attitude_filter test/test_main.cpp test/test_attitude_filter.cpp)
  target_compile_options(test_attitude_filter PRIVATE ${WARNINGS})
  target_link_libraries(test_attitude_filter ${PROJECT_NAME})
  catkin_add_gtest(test_mpu9250 test/test_main.cpp test/test_mpu9250.cpp)
  target_compile_options(test_mpu9250 PRIVATE ${WARNINGS})
  target_link_libraries(test_mpu9250 ${PROJECT_NAME}_mpu9250)
  add_rostest(test/attitude_node.test)
  add_rostest(test/attitude_nodelet.test)
  add_rostest(test/mpu9250_node_sim.test)
  add_rostest(test/mpu9250_node_missing_device.test)
  add_rostest(test/calibrate_imu.test)
endif()
