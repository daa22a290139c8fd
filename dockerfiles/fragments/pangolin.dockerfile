# Fragment: Pangolin, which ORB-SLAM2/3 link even with the viewer off.
# Pinned to the tag v0.6 (the last release with the API ORB-SLAM2 and
# ORB-SLAM3 v1.0 build against; master needs C++17 and renamed headers).
ARG PANGOLIN_COMMIT=v0.6
RUN git clone https://github.com/stevenlovegrove/Pangolin.git /opt/src/Pangolin \
 && cd /opt/src/Pangolin && git checkout "${PANGOLIN_COMMIT}" \
 && cmake -H. -Bbuild -DCMAKE_BUILD_TYPE=Release -DBUILD_EXAMPLES=OFF -DBUILD_TOOLS=OFF \
 && make -C build -j"$(nproc)" && make -C build install && ldconfig
