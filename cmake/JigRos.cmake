# Finds what ros/ (the jig_ros node) needs, all from Debian 12's ROS 1 packages
# (scripts/install-deps): roscpp and the message packages through the CMake
# configs catkin generated for them (/usr/lib/<arch>/cmake/roscpp,
# /usr/share/<pkg>/cmake; plain find_package, no catkin workspace), and
# gencpp/genpy (run with Debian's /usr/bin/python3, which has genmsg) to
# generate ros/srv/Plan.srv. Sets JIG_ROS_FOUND; says what is missing otherwise.
set(JIG_ROS_FOUND OFF)
set(_jig_ros_missing "")
foreach(pkg roscpp std_msgs geometry_msgs visualization_msgs trajectory_msgs sensor_msgs)
  find_package(${pkg} CONFIG QUIET)
  if(NOT ${pkg}_FOUND)
    list(APPEND _jig_ros_missing ${pkg})
  endif()
endforeach()
# The interpreter of Debian's python3-genmsg (not a pyenv/venv python3 earlier on PATH).
find_program(JIG_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_file(JIG_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_file(JIG_GENSRV_PY gensrv_py.py PATHS /usr/lib/genpy NO_DEFAULT_PATH)
find_path(JIG_GENCPP_TEMPLATES srv.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
find_program(JIG_ROSCORE roscore)
foreach(v JIG_ROS_PYTHON JIG_GENCPP JIG_GENSRV_PY JIG_GENCPP_TEMPLATES JIG_ROSCORE)
  if(NOT ${v})
    list(APPEND _jig_ros_missing ${v})
  endif()
endforeach()
foreach(module grasp vision calib arm)
  if(NOT TARGET jig::${module})
    list(APPEND _jig_ros_missing jig::${module})
  endif()
endforeach()
if(_jig_ros_missing)
  message(STATUS "ros/ (jig_ros) not built: missing ${_jig_ros_missing} (scripts/install-deps installs ROS 1)")
else()
  set(JIG_ROS_FOUND ON)
  message(STATUS "ros/ (jig_ros): roscpp ${roscpp_VERSION}")
endif()
