# SVO 1.0 (Forster, Pizzoli, Scaramuzza, ICRA 2014), pinned upstream commits,
# built with plain CMake (USE_ROS FALSE, g2o off) on Ubuntu 18.04, plus the
# driver svo_run (this folder): SVO has no dataset front end without ROS.
# NOT buildable on the evalctl build machines (no registry, no GitHub).
FROM ubuntu:18.04
# evalctl-include: ubuntu-toolchain.dockerfile
# Sophus before templating (SVO 1.0 uses Sophus::SE3), fast, vikit_common, SVO.
ARG SOPHUS_COMMIT=a621ff
ARG FAST_COMMIT=b81b578819819d347675b4f3bdce14e3539c9280
ARG VIKIT_COMMIT=c25f76724049095b2aaea3c6e3bb0519f622359b
ARG SVO_COMMIT=f29425b9beaa089018b467d19352fe55e6206771
COPY svo_run.cpp /opt/src/svo_run.cpp
RUN mkdir -p /opt/svo_ws && cd /opt/svo_ws \
 && git clone https://github.com/strasdat/Sophus.git && cd Sophus && git checkout "${SOPHUS_COMMIT}" \
 && cmake -H. -Bbuild -DCMAKE_BUILD_TYPE=Release && make -C build -j"$(nproc)" && make -C build install \
 && cd /opt/svo_ws && git clone https://github.com/uzh-rpg/fast.git && cd fast && git checkout "${FAST_COMMIT}" \
 && cmake -H. -Bbuild -DCMAKE_BUILD_TYPE=Release && make -C build -j"$(nproc)" \
 && cd /opt/svo_ws && git clone https://github.com/uzh-rpg/rpg_vikit.git && cd rpg_vikit && git checkout "${VIKIT_COMMIT}" \
 && sed -i 's/^SET(USE_ROS TRUE)/SET(USE_ROS FALSE)/; s/-march=native//' vikit_common/CMakeLists.txt \
 && cmake -Hvikit_common -Bvikit_common/build -DCMAKE_BUILD_TYPE=Release && make -C vikit_common/build -j"$(nproc)" \
 && cd /opt/svo_ws && git clone https://github.com/uzh-rpg/rpg_svo.git && cd rpg_svo && git checkout "${SVO_COMMIT}" \
 && sed -i 's/^SET(USE_ROS TRUE)/SET(USE_ROS FALSE)/; s/-march=native//' svo/CMakeLists.txt \
 && cp /opt/src/svo_run.cpp svo/test/svo_run.cpp \
 && printf 'ADD_EXECUTABLE(svo_run test/svo_run.cpp)\nTARGET_LINK_LIBRARIES(svo_run svo)\n' >> svo/CMakeLists.txt \
 && cmake -Hsvo -Bsvo/build -DCMAKE_BUILD_TYPE=Release \
      -Dfast_DIR=/opt/svo_ws/fast/build -Dvikit_common_DIR=/opt/svo_ws/rpg_vikit/vikit_common/build \
 && make -C svo/build -j"$(nproc)" \
 && mkdir -p /opt/svo/bin && cp svo/bin/svo_run /opt/svo/bin/ \
 && echo "/opt/svo_ws/rpg_svo/svo/lib" > /etc/ld.so.conf.d/svo.conf \
 && echo "/opt/svo_ws/rpg_vikit/vikit_common/lib" >> /etc/ld.so.conf.d/svo.conf \
 && echo "/opt/svo_ws/fast/build" >> /etc/ld.so.conf.d/svo.conf && ldconfig
ENV SVO_RUN=/opt/svo/bin/svo_run
# evalctl-include: runner-layout.dockerfile
COPY runners/svo/ /opt/runner/
ENTRYPOINT ["/opt/runner/run"]
