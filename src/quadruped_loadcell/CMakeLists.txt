cmake_minimum_required(VERSION 3.10)
project(quadruped_loadcell)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater geometry_msgs nodelet pluginlib
                                        quadruped_common roscpp std_msgs std_srvs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMAVR REQUIRED simavr)
pkg_check_modules(LIBELF REQUIRED libelf)
find_program(AVR_GCC avr-gcc REQUIRED)
find_program(AVR_SIZE avr-size REQUIRED)
find_program(MAKE_PROGRAM NAMES make gmake REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater geometry_msgs nodelet quadruped_common roscpp std_msgs std_srvs)

set(warnings -Wall -Wextra -Werror)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# ROS-free core: framing (lc_frame.h), decoding, calibration, tare, clock alignment, termios port.
add_library(${PROJECT_NAME}_core src/bridge_core.cpp src/serial_port.cpp)
target_compile_features(${PROJECT_NAME}_core PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${warnings})

# ROS wrapper (one class) as a nodelet library; loadcell_bridge is a 5-line main around the same class.
add_library(${PROJECT_NAME}_nodelet src/loadcell_bridge.cpp src/loadcell_bridge_nodelet.cpp)
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})

add_executable(loadcell_bridge src/loadcell_bridge_main.cpp)
target_compile_options(loadcell_bridge PRIVATE ${warnings})
target_link_libraries(loadcell_bridge ${PROJECT_NAME}_nodelet ${catkin_LIBRARIES})

# Calibration tool: scale from a known weight (rosrun quadruped_loadcell calibrate).
add_executable(calibrate src/calibrate.cpp)
target_compile_options(calibrate PRIVATE ${warnings})
target_link_libraries(calibrate ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(calibrate ${catkin_EXPORTED_TARGETS})

# Firmware: the plain Makefile (avr-gcc, avr-libc) into the devel share space, built with the package.
set(firmware_dir ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/firmware)
set(firmware_elf ${firmware_dir}/loadcell.elf)
file(GLOB firmware_sources ${PROJECT_SOURCE_DIR}/firmware/*.c ${PROJECT_SOURCE_DIR}/firmware/*.h
     ${PROJECT_SOURCE_DIR}/firmware/Makefile)
add_custom_command(
  OUTPUT ${firmware_elf}
  COMMAND ${CMAKE_COMMAND} -E env MAKEFLAGS= ${MAKE_PROGRAM} -C ${PROJECT_SOURCE_DIR}/firmware BUILD=${firmware_dir}
  DEPENDS ${firmware_sources} ${PROJECT_SOURCE_DIR}/include/${PROJECT_NAME}/lc_frame.h
  COMMENT "Building the Nano firmware (avr-gcc)")
add_custom_target(${PROJECT_NAME}_firmware ALL DEPENDS ${firmware_elf})

# simavr runner: the firmware ELF on an emulated ATmega328P with an HX711 and a pty UART bridge.
add_executable(loadcell_simavr src/simavr/hx711_part.cpp src/simavr/loadcell_simavr.cpp)
target_compile_options(loadcell_simavr PRIVATE ${warnings})
target_include_directories(loadcell_simavr SYSTEM PRIVATE ${SIMAVR_INCLUDE_DIRS} ${LIBELF_INCLUDE_DIRS})
target_compile_definitions(loadcell_simavr PRIVATE FIRMWARE_ELF="${firmware_elf}")
target_link_libraries(loadcell_simavr ${SIMAVR_LIBRARIES} ${LIBELF_LIBRARIES} util pthread)
add_dependencies(loadcell_simavr ${PROJECT_NAME}_firmware)

# Benchmarks (not tests): decode cost per sample; pty-to-topic latency (bench/latency.launch).
add_executable(loadcell_decode_benchmark bench/decode_benchmark.cpp)
target_compile_options(loadcell_decode_benchmark PRIVATE ${warnings})
target_link_libraries(loadcell_decode_benchmark ${PROJECT_NAME}_core)
add_executable(loadcell_latency_benchmark bench/latency_benchmark.cpp)
target_compile_options(loadcell_latency_benchmark PRIVATE ${warnings})
target_link_libraries(loadcell_latency_benchmark ${PROJECT_NAME}_core ${catkin_LIBRARIES} util)
add_dependencies(loadcell_latency_benchmark ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS calibrate loadcell_bridge loadcell_decode_benchmark loadcell_latency_benchmark loadcell_simavr
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY bench firmware DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_${PROJECT_NAME} test/gtest_main.cpp test/test_frame.cpp test/test_bridge_core.cpp
                   test/test_serial_port.cpp)
  target_compile_options(test_${PROJECT_NAME} PRIVATE ${warnings})
  target_link_libraries(test_${PROJECT_NAME} ${PROJECT_NAME}_core util)

  # The firmware build as a test: runs the Makefile from scratch and reports flash/RAM (avr-size).
  catkin_add_gtest(test_firmware_build test/gtest_main.cpp test/test_firmware_build.cpp)
  target_compile_options(test_firmware_build PRIVATE ${warnings})
  target_compile_definitions(
    test_firmware_build PRIVATE FIRMWARE_SRC="${PROJECT_SOURCE_DIR}/firmware"
                                FIRMWARE_TEST_BUILD="${CMAKE_CURRENT_BINARY_DIR}/firmware_test" AVR_SIZE="${AVR_SIZE}"
                                MAKE_PROGRAM="${MAKE_PROGRAM}")

  add_rostest(test/bridge_pty.test)
  add_rostest(test/bridge_simavr.test DEPENDENCIES loadcell_simavr)
  add_rostest(test/bridge_simavr_nodelet.test DEPENDENCIES loadcell_simavr)
  add_rostest(test/bridge_simavr_rate.test DEPENDENCIES loadcell_simavr)
endif()
