# ORB-SLAM2 (Mur-Artal & Tardós, T-RO 2017): raulmur/ORB_SLAM2 at the commit pinned in
# algorithms.yaml `images: orb_slam2` (fetched by evalctl into src/ORB_SLAM2), with its bundled
# DBoW2 and g2o, on evalctl's Debian 12 base. Plain CMake, no ROS, the Pangolin viewer compiled
# out (no Pangolin, no OpenGL, no X): the binaries link only DBoW2, g2o and OpenCV.
# Programs: Examples/Monocular/mono_tum and Examples/RGB-D/rgbd_tum (runners/orb_slam2).
# Fixes for gcc 12 / OpenCV 4.6: patches/ORB_SLAM2/*.patch (one fix each, header says why) and
# the scripted edits below, each followed by a grep that fails the build if it did not happen.
# example-patches/ORB_SLAM2/*.patch change only the examples (each frame's tracking time written
# to FrameTimes.txt) and apply after the library build.

FROM evalctl/base:bookworm AS build
# evalctl-include: cv-dev.dockerfile
# evalctl-include: apply-patches.dockerfile
COPY headless/ /build/headless/
WORKDIR /build/src/ORB_SLAM2

# Edit 1 — portable code: -march=native (in CMakeLists.txt, Thirdparty/DBoW2/CMakeLists.txt and
# Thirdparty/g2o/CMakeLists.txt, and the unused Examples/ROS one) becomes $EVALCTL_MARCH, the
# same for ORB-SLAM2 and both libraries (Eigen's alignment must agree across them).
RUN set -eu; \
    for f in CMakeLists.txt Thirdparty/DBoW2/CMakeLists.txt Thirdparty/g2o/CMakeLists.txt; do \
      grep -q -- '-march=native' "$f" || { echo "evalctl: no -march=native in $f: upstream changed" >&2; exit 1; }; \
    done; \
    for f in $(grep -rlI --include=CMakeLists.txt --include='*.cmake' -- '-march=native' .); do \
      sed -i "s/-march=native/${EVALCTL_MARCH}/g" "$f"; \
    done; \
    for f in CMakeLists.txt Thirdparty/DBoW2/CMakeLists.txt Thirdparty/g2o/CMakeLists.txt; do \
      grep -q -- "${EVALCTL_MARCH}" "$f"; \
    done; \
    if grep -rnI --include=CMakeLists.txt --include='*.cmake' -- '-march=native' .; then \
      echo "evalctl: -march=native left (above)" >&2; exit 1; fi

# Edit 2 — OpenCV 4: `find_package(OpenCV 3.0 …)` (ORB-SLAM2 and DBoW2, and the unused
# Examples/ROS) refuses 4.6 (OpenCV's version file accepts only its own major version); ask for
# 4. The 2.4.3 fallback after it is then never reached.
RUN set -eu; \
    for f in CMakeLists.txt Thirdparty/DBoW2/CMakeLists.txt; do \
      grep -q 'find_package(OpenCV 3\.0' "$f" || { echo "evalctl: no find_package(OpenCV 3.0 in $f" >&2; exit 1; }; \
    done; \
    for f in $(grep -rlI --include=CMakeLists.txt 'find_package(OpenCV 3\.0' .); do \
      sed -i 's/find_package(OpenCV 3\.0/find_package(OpenCV 4/' "$f"; \
    done; \
    grep -q 'find_package(OpenCV 4' CMakeLists.txt; grep -q 'find_package(OpenCV 4' Thirdparty/DBoW2/CMakeLists.txt; \
    if grep -rnI --include=CMakeLists.txt 'find_package(OpenCV 3' .; then exit 1; fi

# Edit 3 — the viewer compiled out, CMake side: no find_package(Pangolin), no Pangolin include
# dirs or libraries, src/Viewer.cc and src/MapDrawer.cc not in the library; instead
# headless/viewer_off.cc (the members the rest calls) and headless/ first on the include path
# (its pangolin/pangolin.h names the two Pangolin symbols the headers still mention; its
# opencv/cv.h replaces the header OpenCV 4 removed).
RUN set -eu; \
    sed -i -E '/find_package\(Pangolin REQUIRED\)/d; /\$\{Pangolin_INCLUDE_DIRS\}/d; /\$\{Pangolin_LIBRARIES\}/d; /^[[:space:]]*src\/(Viewer|MapDrawer)\.cc[[:space:]]*$/d' CMakeLists.txt; \
    printf '\n# evalctl: the viewer compiled out (dockerfiles/orb_slam2/headless/viewer_off.cc)\ntarget_sources(${PROJECT_NAME} PRIVATE /build/headless/viewer_off.cc)\n' >> CMakeLists.txt; \
    if grep -n -i pangolin CMakeLists.txt; then echo "evalctl: Pangolin left in CMakeLists.txt" >&2; exit 1; fi; \
    if grep -nE 'src/(Viewer|MapDrawer)\.cc' CMakeLists.txt; then echo "evalctl: viewer sources left" >&2; exit 1; fi; \
    grep -q '^src/System.cc' CMakeLists.txt; grep -q 'viewer_off.cc' CMakeLists.txt

# Build: DBoW2 and g2o (bundled, into their lib/), then the library and the two examples.
# headless/evalctl_compat.h is force-included (OpenCV 4's legacy C constants and <unistd.h>,
# see its header). --as-needed: the binaries record only the OpenCV modules they use, so the
# runtime stage needs only those. C++11 for all three, as ORB-SLAM2 asks for itself (gcc 12's
# default is C++17). /usr/include/opencv4 explicitly: the force-included header is also seen by
# CMake's compiler checks, which do not get OpenCV's include directory.
ARG EVALCTL_CXXFLAGS="-std=c++11 -I/build/headless -I/usr/include/opencv4 -include /build/headless/evalctl_compat.h"
RUN set -eu; \
    cmake -S Thirdparty/DBoW2 -B Thirdparty/DBoW2/build -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_FLAGS="${EVALCTL_CXXFLAGS}" -DCMAKE_SHARED_LINKER_FLAGS=-Wl,--as-needed; \
    make -C Thirdparty/DBoW2/build -j"$(nproc)"; \
    cmake -S Thirdparty/g2o -B Thirdparty/g2o/build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-std=c++11; \
    make -C Thirdparty/g2o/build -j"$(nproc)"; \
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="${EVALCTL_CXXFLAGS}" \
      -DCMAKE_SHARED_LINKER_FLAGS=-Wl,--as-needed -DCMAKE_EXE_LINKER_FLAGS=-Wl,--as-needed; \
    make -C build -j"$(nproc)" mono_tum rgbd_tum

# Patches that touch only the examples: example-patches/ORB_SLAM2/*.patch (each header says what
# and why; the same rules as patches/), applied after the library is built, so editing one
# rebuilds the two examples alone.
COPY example-patches/ /build/example-patches/
RUN set -eu; \
    for p in /build/example-patches/ORB_SLAM2/*.patch; do \
      [ -e "$p" ] || continue; \
      echo "evalctl: applying $p to src/ORB_SLAM2"; \
      patch -p1 --forward --fuzz=0 --batch --no-backup-if-mismatch < "$p" \
        || { echo "evalctl: patch $p does not apply to src/ORB_SLAM2: fix or remove it" >&2; exit 1; }; \
    done; \
    grep -q 'FrameTimes.txt' Examples/Monocular/mono_tum.cc; grep -q 'FrameTimes.txt' Examples/RGB-D/rgbd_tum.cc; \
    make -C build -j"$(nproc)" mono_tum rgbd_tum
ENV EVALCTL_INSTALL=/opt/orb_slam
RUN set -eu; \
    mkdir -p /opt/orb_slam/lib /opt/orb_slam/Examples/Monocular /opt/orb_slam/Examples/RGB-D; \
    cp lib/libORB_SLAM2.so Thirdparty/DBoW2/lib/libDBoW2.so Thirdparty/g2o/lib/libg2o.so /opt/orb_slam/lib/; \
    cp Examples/Monocular/mono_tum /opt/orb_slam/Examples/Monocular/; \
    cp Examples/RGB-D/rgbd_tum /opt/orb_slam/Examples/RGB-D/; \
    cp LICENSE.txt /opt/orb_slam/; \
    if readelf -d /opt/orb_slam/lib/*.so /opt/orb_slam/Examples/*/* | grep -iE 'pangolin|libGL|libX11'; then \
      echo "evalctl: the viewer is not compiled out (above)" >&2; exit 1; fi

# evalctl-include: runtime-packages.dockerfile

# Runtime: the Debian packages the binaries load (computed above: the OpenCV modules ORB-SLAM2
# uses, e.g. libopencv-core406, and the C++ runtime), python3 for the runner.
FROM evalctl/base:bookworm
COPY --from=build /opt/orb_slam/ /opt/orb_slam/
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      python3 $(cat /opt/orb_slam/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* \
 && echo /opt/orb_slam/lib > /etc/ld.so.conf.d/orb_slam.conf && ldconfig \
 && if ldd /opt/orb_slam/lib/*.so /opt/orb_slam/Examples/*/* | grep 'not found'; then \
      echo "evalctl: a runtime library is missing (above)" >&2; exit 1; fi
# The ORB vocabulary evalctl caches on the host (context.yaml host_files): the official
# ORBvoc.txt of this repository when it could be fetched, else a trained one (same DBoW2 text
# format); its bytes enter the image tag, hence the run key.
COPY vocab/ORBvoc.txt /opt/vocab/ORBvoc.txt
ENV ORB_SLAM_ROOT=/opt/orb_slam ORB_SLAM_VOCABULARY=/opt/vocab/ORBvoc.txt
# evalctl-include: runner-layout.dockerfile
COPY runners/orb_slam2/ /opt/runner/
RUN chmod 0755 /opt/runner/run && chmod -R a+rX /opt/runner /opt/common /opt/vocab /opt/orb_slam
ENTRYPOINT ["/opt/runner/run"]
