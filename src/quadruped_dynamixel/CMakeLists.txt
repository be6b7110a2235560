cmake_minimum_required(VERSION 3.10)
project(quadruped_dynamixel)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater nodelet pluginlib quadruped_common roscpp
                                        sensor_msgs std_msgs std_srvs urdf)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_emulator
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater nodelet quadruped_common roscpp sensor_msgs std_msgs std_srvs urdf)

set(warnings -Wall -Wextra -Werror)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# ROS-free core: Protocol 2.0 packets, serial port, bus master, joint mapping, driver state machine.
add_library(${PROJECT_NAME}_core src/bus.cpp src/driver.cpp src/joint_mapping.cpp src/protocol.cpp
                                 src/serial_port.cpp)
target_compile_features(${PROJECT_NAME}_core PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${warnings})

# ROS-free bus emulator (12 XM430s on a pty) with a pluggable motion model.
add_library(${PROJECT_NAME}_emulator src/bus_emulator.cpp src/pty_bus_emulator.cpp src/servo_model.cpp)
target_compile_features(${PROJECT_NAME}_emulator PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_emulator PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_emulator ${PROJECT_NAME}_core util pthread)

add_executable(bus_emulator src/bus_emulator_main.cpp)
target_compile_options(bus_emulator PRIVATE ${warnings})
target_link_libraries(bus_emulator ${PROJECT_NAME}_emulator)

# Tools: find/assign IDs and baud (setup), zero offsets and directions (calibration).
add_executable(dynamixel_setup src/setup_tool.cpp)
target_compile_options(dynamixel_setup PRIVATE ${warnings})
target_include_directories(dynamixel_setup SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(dynamixel_setup ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})
add_executable(dynamixel_calibrate src/calibrate_tool.cpp)
target_compile_options(dynamixel_calibrate PRIVATE ${warnings})
target_include_directories(dynamixel_calibrate SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(dynamixel_calibrate ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})

# ROS wrapper (one class) as a nodelet library; dynamixel_node is a 5-line main around the same class.
add_library(${PROJECT_NAME}_nodelet src/dynamixel_node.cpp src/dynamixel_nodelet.cpp)
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})
add_executable(dynamixel_node src/dynamixel_node_main.cpp)
target_compile_options(dynamixel_node PRIVATE ${warnings})
target_link_libraries(dynamixel_node ${PROJECT_NAME}_nodelet ${catkin_LIBRARIES})

# Benchmark (not a test): bus cycle on the emulator at 1/3/4 Mbps, CPU per cycle, packet build/parse cost.
add_executable(bench_bus bench/bench_bus.cpp)
target_compile_options(bench_bus PRIVATE ${warnings})
target_link_libraries(bench_bus ${PROJECT_NAME}_emulator)

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_emulator ${PROJECT_NAME}_nodelet
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS bench_bus bus_emulator dynamixel_calibrate dynamixel_node dynamixel_setup
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY udev DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_${PROJECT_NAME} test/test_protocol.cpp test/test_mapping.cpp test/test_emulator.cpp
                   test/test_driver.cpp)
  target_compile_options(test_${PROJECT_NAME} PRIVATE ${warnings})
  target_link_libraries(test_${PROJECT_NAME} ${PROJECT_NAME}_emulator ${PROJECT_NAME}_core)
  catkin_add_gtest(test_setup_tool test/test_setup_tool.cpp)
  target_compile_options(test_setup_tool PRIVATE ${warnings})
  target_compile_definitions(test_setup_tool PRIVATE SETUP_TOOL="$<TARGET_FILE:dynamixel_setup>")
  target_link_libraries(test_setup_tool ${PROJECT_NAME}_emulator)
  add_dependencies(test_setup_tool dynamixel_setup)
  # dynamixel_node (and the nodelet) against bus_emulator: start-up, following, e-stop, torque service, faults.
  foreach(t node nodelet corrupt silent missing low_voltage slow_bus)
    add_rostest(test/dynamixel_${t}.test DEPENDENCIES dynamixel_node bus_emulator ${PROJECT_NAME}_nodelet)
  endforeach()
endif()
