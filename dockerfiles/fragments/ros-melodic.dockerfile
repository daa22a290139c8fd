# Fragment (Ubuntu 18.04): ROS Melodic base from the ROS apt repository, for
# LSD-SLAM's catkin packages, plus Python 3.8 for the runner.
RUN apt-get update && apt-get install -y --no-install-recommends ca-certificates gnupg curl \
 && echo "deb http://packages.ros.org/ros/ubuntu bionic main" > /etc/apt/sources.list.d/ros-latest.list \
 && curl -sSL 'https://raw.githubusercontent.com/ros/rosdistro/master/ros.asc' | apt-key add - \
 && apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      ros-melodic-ros-base ros-melodic-cv-bridge ros-melodic-dynamic-reconfigure ros-melodic-image-transport \
      ros-melodic-roslib ros-melodic-libg2o build-essential cmake git python3.8 \
      libsuitesparse-dev libeigen3-dev libboost-all-dev liblapack-dev libopencv-dev \
 && rm -rf /var/lib/apt/lists/* \
 && ln -sf /usr/bin/python3.8 /usr/local/bin/python3
ENV ROS_DISTRO=melodic
