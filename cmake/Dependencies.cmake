# Every dependency comes from a Debian 12 package; scripts/setup installs them.
find_package(PkgConfig REQUIRED)

# ROS 1 rosbag without catkin, from plain pkg-config and find_library. rosbag/bag.h includes
# the ROS 2 pluginlib that Debian ships, so its nested include folders and libraries are added.
pkg_check_modules(ROSMSGS REQUIRED IMPORTED_TARGET
  roscpp_serialization rostime cpp_common std_msgs geometry_msgs sensor_msgs nav_msgs
  tf2_msgs visualization_msgs)
set(ROSBAG_EXTRA_INCLUDES)
foreach(sub pluginlib class_loader ament_index_cpp rcpputils rcutils)
  list(APPEND ROSBAG_EXTRA_INCLUDES /usr/include/${sub})
endforeach()
set(ROSBAG_LIBS)
foreach(lib rosbag_storage roslz4 console_bridge class_loader ament_index_cpp rcpputils rcutils
    tinyxml2 boost_filesystem)
  find_library(ROSLIB_${lib} ${lib} REQUIRED)
  list(APPEND ROSBAG_LIBS ${ROSLIB_${lib}})
endforeach()
add_library(rosbag_storage_plain INTERFACE)
target_include_directories(rosbag_storage_plain SYSTEM INTERFACE ${ROSBAG_EXTRA_INCLUDES})
target_link_libraries(rosbag_storage_plain INTERFACE ${ROSBAG_LIBS} PkgConfig::ROSMSGS)

# imgcodecs only for the tests (a reference codec): on Debian it pulls in GDAL and ~120 shared
# libraries, 0.12 s of start-up for every command; pccbf decodes with libpng and libjpeg-turbo.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs dnn)
find_package(PNG REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
# render/ draws text with FreeType through OpenCV's contrib module `freetype`.
if(NOT TARGET opencv_freetype)
  message(FATAL_ERROR "OpenCV's freetype module is missing: install the Debian package libopencv-contrib-dev")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(LAPACK REQUIRED)  # dsytrf/dsytrs of the planner's KKT solver
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search)
find_package(nanoflann REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(CLI11 CONFIG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# Our bag reader decompresses chunks itself (replay/internal/bag_records.cpp).
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(BZip2 REQUIRED)
