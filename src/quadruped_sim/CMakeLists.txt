cmake_minimum_required(VERSION 3.10)
project(quadruped_sim)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater geometry_msgs nav_msgs quadruped_msgs
                                        rosgraph_msgs roscpp sensor_msgs std_msgs std_srvs)
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED ode)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES quadruped_sim_core
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater geometry_msgs nav_msgs quadruped_msgs rosgraph_msgs roscpp
                 sensor_msgs std_msgs std_srvs
  DEPENDS EIGEN3 urdfdom)

set(WARN -Wall -Wextra -Werror)

# ROS-free core: model import, terrain, sensor and human models, the ODE world.
add_library(quadruped_sim_core src/robot_model.cpp src/sensor_models.cpp src/simulator.cpp src/terrain.cpp)
target_compile_features(quadruped_sim_core PUBLIC cxx_std_17)
target_compile_options(quadruped_sim_core PRIVATE ${WARN})
target_include_directories(quadruped_sim_core PUBLIC include)
target_include_directories(quadruped_sim_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS}
                                                            ${ODE_INCLUDE_DIRS})
target_link_libraries(quadruped_sim_core ${urdfdom_LIBRARIES} ${ODE_LIBRARIES})

# ROS wrapper.
add_executable(sim_node src/sim_node.cpp)
target_compile_options(sim_node PRIVATE ${WARN})
target_include_directories(sim_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(sim_node quadruped_sim_core ${catkin_LIBRARIES})
add_dependencies(sim_node ${catkin_EXPORTED_TARGETS})

# Benchmark helpers (not tests): trivial echo controller for lockstep, and the core benchmark.
add_executable(echo_controller bench/echo_controller.cpp)
target_compile_options(echo_controller PRIVATE ${WARN})
target_compile_features(echo_controller PRIVATE cxx_std_17)
target_include_directories(echo_controller SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(echo_controller ${catkin_LIBRARIES})

add_executable(sim_benchmark bench/sim_benchmark.cpp)
target_compile_options(sim_benchmark PRIVATE ${WARN})
target_link_libraries(sim_benchmark quadruped_sim_core)
target_compile_definitions(sim_benchmark PRIVATE
                           URDF_PATH="${CMAKE_CURRENT_SOURCE_DIR}/../quadruped_description/urdf/quadruped.urdf")

install(TARGETS echo_controller quadruped_sim_core sim_benchmark sim_node
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(kdl_parser REQUIRED)
  find_package(orocos_kdl REQUIRED)
  set(DESC_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../quadruped_description")
  catkin_add_gtest(test_sim_core test/test_main.cpp test/test_model.cpp test/test_simulator.cpp test/test_terrain.cpp)
  target_compile_options(test_sim_core PRIVATE ${WARN})
  target_compile_definitions(test_sim_core PRIVATE URDF_PATH="${DESC_DIR}/urdf/quadruped.urdf"
                             STANCE_PATH="${DESC_DIR}/config/nominal_stance.yaml")
  target_include_directories(test_sim_core SYSTEM PRIVATE ${kdl_parser_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(test_sim_core quadruped_sim_core ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES})
  add_rostest(test/sim_node.test)
  add_rostest(test/sim_launch.test)
endif()
