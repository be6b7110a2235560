cmake_minimum_required(VERSION 3.10)
project(quadruped_sim)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater geometry_msgs nav_msgs nodelet pluginlib
                                        quadruped_common quadruped_dynamixel quadruped_loadcell quadruped_msgs roscpp rosgraph_msgs sensor_msgs
                                        std_msgs std_srvs)
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED ode)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_hardware
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater geometry_msgs nav_msgs nodelet quadruped_common quadruped_dynamixel
                 quadruped_loadcell quadruped_msgs roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs
  DEPENDS EIGEN3 urdfdom)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(WARN -Wall -Wextra -Werror)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS} ${ODE_INCLUDE_DIRS})

# ROS-free core: model import, terrain, sensor and human models, the ODE world.
add_library(${PROJECT_NAME}_core src/human_model.cpp src/robot_model.cpp src/sensor_models.cpp src/servo_model.cpp
                                 src/simulator.cpp src/terrain.cpp)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${WARN})
target_link_libraries(${PROJECT_NAME}_core ${urdfdom_LIBRARIES} ${ODE_LIBRARIES} ${quadruped_common_LIBRARIES})
add_dependencies(${PROJECT_NAME}_core ${catkin_EXPORTED_TARGETS})

# ROS-free emulated hardware: the simulated servos on quadruped_dynamixel's bus emulator, the load cell as
# lc_frame samples on a pty (sim_node ~servo_bus / ~loadcell_port).
add_library(${PROJECT_NAME}_hardware src/emulated_hardware.cpp)
target_compile_options(${PROJECT_NAME}_hardware PRIVATE ${WARN})
target_link_libraries(${PROJECT_NAME}_hardware ${PROJECT_NAME}_core ${quadruped_dynamixel_LIBRARIES})
add_dependencies(${PROJECT_NAME}_hardware ${catkin_EXPORTED_TARGETS})

# ROS wrapper (one class, SimRos) as a nodelet library; sim_node is a 5-line main around the same class.
add_library(${PROJECT_NAME}_nodelet src/sim_nodelet.cpp src/sim_ros.cpp)
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE ${WARN})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_hardware ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})

add_executable(sim_node src/sim_node_main.cpp)
target_compile_options(sim_node PRIVATE ${WARN})
target_link_libraries(sim_node ${PROJECT_NAME}_nodelet ${catkin_LIBRARIES})

# Benchmark programs (not tests): trivial echo controller for lockstep, and the core benchmark.
add_executable(echo_controller bench/echo_controller.cpp)
target_compile_options(echo_controller PRIVATE ${WARN})
target_link_libraries(echo_controller ${catkin_LIBRARIES})

add_executable(sim_benchmark bench/sim_benchmark.cpp)
target_compile_options(sim_benchmark PRIVATE ${WARN})
target_include_directories(sim_benchmark SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(sim_benchmark ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})

add_executable(ode_reference bench/ode_reference.cpp)
target_compile_options(ode_reference PRIVATE ${WARN})
target_link_libraries(ode_reference ${ODE_LIBRARIES})

add_executable(solver_accuracy bench/solver_accuracy.cpp)
target_compile_options(solver_accuracy PRIVATE ${WARN})
target_include_directories(solver_accuracy SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(solver_accuracy ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})

install(TARGETS echo_controller ode_reference ${PROJECT_NAME}_core ${PROJECT_NAME}_hardware ${PROJECT_NAME}_nodelet sim_benchmark sim_node
                solver_accuracy
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
catkin_install_python(PROGRAMS bench/measure_rtf.py bench/walk_command.py scripts/ground_truth_to_imu.py
                      scripts/urdf_without_root_inertia.py
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES bench/lockstep_benchmark.launch bench/loop_benchmark.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)
install(PROGRAMS bench/run_all.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(kdl_parser REQUIRED)
  find_package(orocos_kdl REQUIRED)
  find_package(quadruped_description REQUIRED)
  set(DESC_DIR "${quadruped_description_SOURCE_PREFIX}")
  catkin_add_gtest(test_sim_core test/test_main.cpp test/test_model.cpp test/test_servo_model.cpp test/test_simulator.cpp
                   test/test_terrain.cpp test/test_human_model.cpp
                   test/test_emulated_hardware.cpp)
  target_compile_options(test_sim_core PRIVATE ${WARN})
  target_compile_definitions(test_sim_core PRIVATE URDF_PATH="${DESC_DIR}/urdf/quadruped.urdf"
                             STANCE_PATH="${DESC_DIR}/config/nominal_stance.yaml")
  target_include_directories(test_sim_core SYSTEM PRIVATE ${kdl_parser_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS}
                             ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_sim_core ${PROJECT_NAME}_hardware ${PROJECT_NAME}_core ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES}
                        ${YAML_CPP_LIBRARIES})
endif()
