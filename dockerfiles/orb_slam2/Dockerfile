# ORB-SLAM2 (Mur-Artal & Tardós), pinned upstream commit, viewer off.
# NOT buildable on the evalctl build machines (no registry for ubuntu:18.04,
# no GitHub): written to be built where both are reachable.
FROM ubuntu:18.04
# evalctl-include: ubuntu-toolchain.dockerfile
# evalctl-include: pangolin.dockerfile
ARG ORB_SLAM2_COMMIT=2bead58200088144f8da5195d81b52ff3f1f69c0
RUN git clone https://github.com/raulmur/ORB_SLAM2.git /opt/orb_slam \
 && cd /opt/orb_slam && git checkout "${ORB_SLAM2_COMMIT}" \
 # Headless: the examples construct System(..., bUseViewer = true); turn it off.
 && sed -i 's/System::\(MONOCULAR\|RGBD\), *true/System::\1,false/' \
      Examples/Monocular/mono_tum.cc Examples/RGB-D/rgbd_tum.cc \
 && grep -q 'System::MONOCULAR,false' Examples/Monocular/mono_tum.cc \
 && grep -q 'System::RGBD,false' Examples/RGB-D/rgbd_tum.cc \
 # usleep needs <unistd.h> with newer compilers (a known build fix).
 && sed -i 's/#include <opencv2\/core\/core.hpp>/#include <opencv2\/core\/core.hpp>\n#include <unistd.h>/' \
      include/System.h \
 && cd Thirdparty/DBoW2 && cmake -H. -Bbuild -DCMAKE_BUILD_TYPE=Release && make -C build -j"$(nproc)" \
 && cd ../g2o && cmake -H. -Bbuild -DCMAKE_BUILD_TYPE=Release && make -C build -j"$(nproc)" \
 && cd ../.. && tar -xzf Vocabulary/ORBvoc.txt.tar.gz -C Vocabulary \
 && cmake -H. -Bbuild -DCMAKE_BUILD_TYPE=Release && make -C build -j"$(nproc)"
ENV ORB_SLAM_ROOT=/opt/orb_slam
# evalctl-include: runner-layout.dockerfile
COPY runners/orb_slam2/ /opt/runner/
ENTRYPOINT ["/opt/runner/run"]
