# LSD-SLAM (Engel, Schöps, Cremers, ECCV 2014): IshitaTakeshi/lsd_slam_noros (tum-vision's
# lsd_slam_core with ROS removed; the original needs rosbuild, Qt4 and QGLViewer, none in
# Debian 12) with RainerKuemmerle/g2o tag 20170730_git (the last tag with the raw-pointer solver
# API LSD-SLAM uses), at the commits pinned in algorithms.yaml `images: lsd_slam` (fetched by
# evalctl into src/), on evalctl's Debian 12 base. Plain CMake, no ROS, no viewer, no FabMap.
# Upstream's main_on_images uses fake timestamps, a display, and writes no trajectory: it is
# replaced by headless/lsd_run.cc (evalctl's; see its header).
# Fixes for gcc 12 / OpenCV 4.6 / Boost 1.74: patches/lsd_slam_noros/*.patch (header says why),
# the scripted edits below, each followed by a grep that fails the build if it did not happen,
# and headless/lsd_compat.h (force-included; see its header).

FROM evalctl/base:bookworm AS build
# evalctl-include: cv-dev.dockerfile
# LSD-SLAM's CMake asks Boost for `atomic` besides system and thread.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends libboost-atomic-dev \
 && rm -rf /var/lib/apt/lists/*
# evalctl-include: apply-patches.dockerfile
# The compatibility headers only: the main (headless/lsd_run.cc) is copied after the library is
# built, so editing it rebuilds neither g2o nor LSD-SLAM.
COPY headless/lsd_compat.h /build/headless/
COPY headless/opencv/ /build/headless/opencv/
WORKDIR /build/src
# CMake must not read or write ~/.cmake/packages.
ARG EVALCTL_CMAKE="-DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON -DCMAKE_EXPORT_NO_PACKAGE_REGISTRY=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_SHARED_LINKER_FLAGS=-Wl,--as-needed -DCMAKE_EXE_LINKER_FLAGS=-Wl,--as-needed"

# g2o 2017 into /opt/g2o; -march=native (its CMakeLists.txt, Release flags) → $EVALCTL_MARCH,
# the same as LSD-SLAM's (Eigen's alignment must agree across them).
RUN set -eu; f=g2o/CMakeLists.txt; \
    grep -q -- '-march=native' "$f" || { echo "evalctl: $f: no -march=native: upstream changed" >&2; exit 1; }; \
    for m in $(grep -rlI --include=CMakeLists.txt --include='*.cmake' -- '-march=native' g2o); do \
      sed -i "s/-march=native/${EVALCTL_MARCH}/g" "$m"; done; \
    grep -q -- "${EVALCTL_MARCH}" "$f"; \
    if grep -rnI --include=CMakeLists.txt --include='*.cmake' -- '-march=native' g2o; then exit 1; fi
RUN cmake -S g2o -B g2o/build ${EVALCTL_CMAKE} -DG2O_BUILD_APPS=OFF -DG2O_BUILD_EXAMPLES=OFF \
      -DCMAKE_INSTALL_PREFIX=/opt/g2o \
 && make -C g2o/build -j"$(nproc)" && make -C g2o/build install

WORKDIR /build/src/lsd_slam_noros
# Edit 1 — portable code: -march=native (cmake/LsdSlamUtil.cmake) → $EVALCTL_MARCH.
RUN set -eu; f=cmake/LsdSlamUtil.cmake; \
    grep -q -- '-march=native' "$f" || { echo "evalctl: $f: no -march=native: upstream changed" >&2; exit 1; }; \
    for m in $(grep -rlI --include=CMakeLists.txt --include='*.cmake' -- '-march=native' .); do \
      sed -i "s/-march=native/${EVALCTL_MARCH}/g" "$m"; done; \
    grep -q -- "${EVALCTL_MARCH}" "$f"; \
    if grep -rnI --include=CMakeLists.txt --include='*.cmake' -- '-march=native' .; then \
      echo "evalctl: -march=native left (above)" >&2; exit 1; fi

# Edit 2 — no FabMap: -DHAVE_FABMAP, the openFABMAP library and the openFabMap subdirectory go
# (it needs OpenCV 2's nonfree module; LSD-SLAM only uses it, #ifdef HAVE_FABMAP, for loop
# candidates beyond its own constraint search).
RUN set -eu; \
    grep -rqI --include=CMakeLists.txt --include='*.cmake' 'HAVE_FABMAP' . || { echo "evalctl: no HAVE_FABMAP: upstream changed" >&2; exit 1; }; \
    for f in $(grep -rlI --include=CMakeLists.txt --include='*.cmake' -iE 'fabmap' .); do \
      sed -i -E '/HAVE_FABMAP/d; /FABMAP_LIB[[:space:]]+openFABMAP/d; /add_subdirectory\([^)]*[Ff]ab[Mm]ap/d' "$f"; \
    done; \
    if grep -rnI --include=CMakeLists.txt --include='*.cmake' -E 'HAVE_FABMAP|FABMAP_LIB[[:space:]]+openFABMAP|add_subdirectory\([^)]*[Ff]ab[Mm]ap' .; then \
      echo "evalctl: FabMap left in the build (above)" >&2; exit 1; fi

# Edit 3 — G2O_SIMULATOR(_DEBUG) and G2O_CLI_LIBRARY(_DEBUG) name libraries g2o builds only with
# its apps (G2O_BUILD_APPS=ON), which LSD-SLAM never uses; FindG2O leaves them NOTFOUND. They are
# linked in cmake/LsdSlamDependencies.cmake (line 40, every target) and in apps/slam/CMakeLists.txt
# (G2O_LIBS of sample_app, lines 7-8 and 12-13). CMake checks every target's libraries when it
# generates, built or not, so sample_app alone fails the configure ("set to NOTFOUND … linked by
# target sample_app"). Drop those lines in both files.
RUN set -eu; f=cmake/LsdSlamDependencies.cmake; a=apps/slam/CMakeLists.txt; \
    grep -q 'G2O_SIMULATOR' "$f" || { echo "evalctl: $f: no G2O_SIMULATOR: upstream changed" >&2; exit 1; }; \
    [ "$(grep -cE '\$\{G2O_(SIMULATOR|CLI_LIBRARY)(_DEBUG)?\}' "$a")" -eq 4 ] \
      || { echo "evalctl: $a: expected four G2O_SIMULATOR/G2O_CLI_LIBRARY lines: upstream changed" >&2; exit 1; }; \
    sed -i '/G2O_SIMULATOR/d' "$f"; sed -i -E '/\$\{G2O_(SIMULATOR|CLI_LIBRARY)(_DEBUG)?\}/d' "$a"; \
    if grep -nE 'G2O_SIMULATOR|G2O_CLI_LIBRARY' "$f" "$a"; then echo "evalctl: G2O_SIMULATOR/G2O_CLI_LIBRARY left (above)" >&2; exit 1; fi; \
    grep -q 'G2O_CORE_LIBRARY' "$f"; grep -q 'G2O_CORE_LIBRARY' "$a"

# Edit 4 — the two OpenCVImageStreamThread files (OpenCV C API capture) go: the library's
# source glob would compile them. (The sample_app target that uses them is never built: only
# main_on_images is.)
RUN set -eu; n=$(find . -name 'OpenCVImageStreamThread.*' | wc -l); \
    [ "$n" -ge 1 ] || { echo "evalctl: no OpenCVImageStreamThread files: upstream changed" >&2; exit 1; }; \
    find . -name 'OpenCVImageStreamThread.*' -delete; \
    [ "$(find . -name 'OpenCVImageStreamThread.*' | wc -l)" -eq 0 ]

# Edit 5 — headless inside the library: no depth-map window (lsd_slam/util/settings.cc
# displayDepthMap = false), and Util::waitKey / waitKeyNoConsume (io_wrapper's
# ImageDisplay_OpenCV) return -1 instead of waiting on a window (slam_system.cc, relocalizer.cc
# and sim3_tracker.cc call them; defining them again in the main would clash at link time).
RUN set -eu; f=lsd_slam/util/settings.cc; \
    grep -qE '^bool displayDepthMap[[:space:]]*=[[:space:]]*true;' "$f" || { echo "evalctl: $f: no displayDepthMap = true" >&2; exit 1; }; \
    sed -i -E 's/^(bool displayDepthMap[[:space:]]*=[[:space:]]*)true;/\1false;/' "$f"; \
    grep -qE '^bool displayDepthMap[[:space:]]*=[[:space:]]*false;' "$f"; \
    d=$(find . -name 'ImageDisplay_OpenCV.c*'); [ "$(echo "$d" | wc -w)" -eq 1 ] || { echo "evalctl: ImageDisplay_OpenCV: found '$d'" >&2; exit 1; }; \
    grep -qE 'cv::waitKey|cvWaitKey' "$d" || { echo "evalctl: $d: no waitKey call: upstream changed" >&2; exit 1; }; \
    sed -i -E 's/(cv::waitKey|cvWaitKey)[[:space:]]*\([^)]*\)/-1/g' "$d"; \
    if grep -nE 'cv::waitKey|cvWaitKey' "$d"; then echo "evalctl: waitKey left in $d (above)" >&2; exit 1; fi; \
    grep -qE 'return[[:space:]]+-1;' "$d"

# Build the library: Release (the build type selects the optimised flags), the image's -march
# and the compatibility header through CMAKE_CXX_FLAGS_RELEASE (LSD-SLAM resets CMAKE_CXX_FLAGS);
# g2o from /opt/g2o (FindG2O only hints /usr/local; the libraries are linked by bare name
# through link_directories(${G2O_ROOT}/lib)).
RUN G2O_ROOT=/opt/g2o cmake -S . -B build ${EVALCTL_CMAKE} \
      -DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG ${EVALCTL_MARCH} -I/build/headless -include /build/headless/lsd_compat.h" \
      -DCMAKE_PREFIX_PATH=/opt/g2o -DG2O_ROOT=/opt/g2o \
 && make -C build -j"$(nproc)" lsd_slam

# Edit 6 — evalctl's main in place of main_on_images (its target has LSD-SLAM's include paths
# and libraries already), then that target alone: the library above is up to date.
COPY headless/lsd_run.cc /build/headless/
RUN set -eu; m=$(find . -path ./build -prune -o -name 'main_on_images.c*' -print); [ "$(echo "$m" | wc -w)" -eq 1 ] || { echo "evalctl: main_on_images: found '$m'" >&2; exit 1; }; \
    cp /build/headless/lsd_run.cc "$m"; grep -q 'evalctl lsd_run' "$m"; \
    make -C build -j"$(nproc)" main_on_images

ENV EVALCTL_INSTALL=/opt/lsd_slam
RUN set -eu; mkdir -p /opt/lsd_slam/bin /opt/lsd_slam/lib /opt/lsd_slam/licences; \
    b=$(find . -type f -name main_on_images -perm -u+x); [ "$(echo "$b" | wc -w)" -eq 1 ] || { echo "evalctl: built main_on_images: found '$b'" >&2; exit 1; }; \
    cp "$b" /opt/lsd_slam/bin/lsd_run; \
    n=0; for l in $(find /opt/g2o -name 'libg2o*.so*' \( -type f -o -type l \)); do cp -a "$l" /opt/lsd_slam/lib/; n=$((n+1)); done; \
    [ "$n" -gt 0 ] || { echo "evalctl: no g2o shared library under /opt/g2o" >&2; exit 1; }; \
    for l in LICENSE LICENSE.txt COPYING; do [ ! -f "$l" ] || cp "$l" /opt/lsd_slam/licences/lsd_slam-$l; done; \
    for l in ../g2o/doc/license-*.txt ../g2o/LICENSE; do [ ! -f "$l" ] || cp "$l" /opt/lsd_slam/licences/g2o-$(basename "$l"); done
# evalctl-include: runtime-packages.dockerfile

# Runtime: the Debian packages the binary loads (computed above), python3 for the runner.
FROM evalctl/base:bookworm
COPY --from=build /opt/lsd_slam/ /opt/lsd_slam/
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      python3 $(cat /opt/lsd_slam/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* \
 && echo /opt/lsd_slam/lib > /etc/ld.so.conf.d/lsd_slam.conf && ldconfig \
 && if ldd /opt/lsd_slam/bin/lsd_run | grep 'not found'; then echo "evalctl: a runtime library is missing (above)" >&2; exit 1; fi
ENV LSD_RUN=/opt/lsd_slam/bin/lsd_run
# evalctl-include: runner-layout.dockerfile
COPY runners/lsd_slam/ /opt/runner/
RUN chmod 0755 /opt/runner/run && chmod -R a+rX /opt/runner /opt/common /opt/lsd_slam
ENTRYPOINT ["/opt/runner/run"]
