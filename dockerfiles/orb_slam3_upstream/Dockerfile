# ORB-SLAM3 v1.0 (Campos et al.), pinned upstream commit, viewer off.
# NOT buildable on the evalctl build machines (no registry, no GitHub).
# The built-in, buildable ORB-SLAM3 image is dockerfiles/orb_slam3_wheel.
FROM ubuntu:20.04
# evalctl-include: ubuntu-toolchain.dockerfile
# evalctl-include: pangolin.dockerfile
ARG ORB_SLAM3_COMMIT=c85e0eada71f42e805a82be42f90995c9f4cc4f6
RUN git clone https://github.com/UZ-SLAMLab/ORB_SLAM3.git /opt/orb_slam \
 && cd /opt/orb_slam && git checkout "${ORB_SLAM3_COMMIT}" \
 && sed -i 's/System::\(MONOCULAR\|RGBD\), *true/System::\1,false/' \
      Examples/Monocular/mono_tum.cc Examples/RGB-D/rgbd_tum.cc \
 && grep -q 'System::MONOCULAR,false' Examples/Monocular/mono_tum.cc \
 && grep -q 'System::RGBD,false' Examples/RGB-D/rgbd_tum.cc \
 # Ubuntu 20.04 ships OpenCV 4.2; ORB-SLAM3 asks for 4.4 but builds with 4.2.
 && sed -i 's/find_package(OpenCV 4.4)/find_package(OpenCV 4.2)/' CMakeLists.txt \
 && chmod +x build.sh && ./build.sh
ENV ORB_SLAM_ROOT=/opt/orb_slam
# evalctl-include: runner-layout.dockerfile
COPY runners/orb_slam2/ /opt/runner/
ENTRYPOINT ["/opt/runner/run"]
