# LSD-SLAM (Engel, Schöps, Cremers, ECCV 2014), pinned upstream commit; only
# lsd_slam_core is built (the viewer is a separate node we never build or run).
# ROS Melodic / Ubuntu 18.04 rather than the original Indigo / 14.04: the
# runner needs Python ≥ 3.7, which trusty never shipped. The two known
# Melodic build fixes are applied below (C++11 flag, g2o from ros-melodic-libg2o
# instead of the bundled lookup; no -march=native so the image runs anywhere).
# NOT buildable on the evalctl build machines (no registry for ubuntu:18.04,
# no GitHub, no ROS apt repository): written to be built where they are.
FROM ubuntu:18.04
# evalctl-include: ros-melodic.dockerfile
ARG LSD_SLAM_COMMIT=5ecf22c99c497301a04dbf5e69fe1791e545b49e
COPY patch_main.py /opt/src/patch_main.py
RUN mkdir -p /opt/lsd_ws/src && cd /opt/lsd_ws/src \
 && git clone https://github.com/tum-vision/lsd_slam.git && cd lsd_slam && git checkout "${LSD_SLAM_COMMIT}" \
 && rm -rf lsd_slam_viewer \
 && python3 /opt/src/patch_main.py lsd_slam_core/src/main_on_images.cpp \
 && sed -i 's/-march=native//g; s/set(CMAKE_CXX_FLAGS$/set(CMAKE_CXX_FLAGS -std=c++11/' lsd_slam_core/CMakeLists.txt \
 && sed -i 's/^bool displayDepthMap = true;/bool displayDepthMap = false;/; s/^bool onSceenInfoDisplay = true;/bool onSceenInfoDisplay = false;/' \
      lsd_slam_core/src/util/settings.cpp \
 && grep -q '^bool displayDepthMap = false;' lsd_slam_core/src/util/settings.cpp \
 && cd /opt/lsd_ws && /bin/bash -c "source /opt/ros/melodic/setup.bash && catkin_make -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-std=c++11"
# What `source devel/setup.bash` sets, as plain ENV (no shell at run time).
ENV ROS_ROOT=/opt/ros/melodic/share/ros \
    ROS_PACKAGE_PATH=/opt/lsd_ws/src:/opt/ros/melodic/share \
    ROS_MASTER_URI=http://127.0.0.1:11311 \
    CMAKE_PREFIX_PATH=/opt/lsd_ws/devel:/opt/ros/melodic \
    LD_LIBRARY_PATH=/opt/lsd_ws/devel/lib:/opt/ros/melodic/lib \
    PATH=/usr/local/bin:/opt/lsd_ws/devel/bin:/opt/ros/melodic/bin:/usr/local/sbin:/usr/sbin:/usr/bin:/sbin:/bin \
    PYTHONPATH=/opt/lsd_ws/devel/lib/python2.7/dist-packages:/opt/ros/melodic/lib/python2.7/dist-packages \
    LSD_SLAM_WS=/opt/lsd_ws
# evalctl-include: runner-layout.dockerfile
COPY runners/lsd_slam/ /opt/runner/
ENTRYPOINT ["/opt/runner/run"]
