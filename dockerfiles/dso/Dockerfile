# DSO — Direct Sparse Odometry (Engel, Koltun, Cremers, TPAMI 2018): JakobEngel/dso at the commit
# pinned in algorithms.yaml `images: dso` (fetched by evalctl into src/dso; its thirdparty/sse2neon
# submodule is ARM-only and not needed), on evalctl's Debian 12 base. Plain CMake, no Pangolin
# (so no viewer and no upstream dso_dataset), no libzip (frames are read from rgb.txt, never a
# zip). Built as upstream's README does (no CMAKE_BUILD_TYPE: upstream's flags -O3 -g, asserts
# kept), with -march=native replaced by the image's ${EVALCTL_MARCH}.
# Fixes for gcc 12 / OpenCV 4.6 / Boost 1.74: patches/dso/*.patch (each header says what and why:
# the flags passed kept and -march=native gone, Boost's bind placeholders, OpenCV 4's imread flags).
# Without Pangolin upstream builds no program: headless/dso_run.cpp (evalctl's; see its header)
# is built beside libdso in DSO's CMake project. It reads rgb.txt as DSO's dataset reader reads a
# frame, undistorts with DSO's own undistorter from the camera.txt the runner writes (RadTan, plus
# k3 when the calibration has one), and runs with no photometric calibration (DSO's mode 1: TUM
# RGB-D and EuRoC publish no response / vignette), unpaced and blocking (linearizeOperation,
# dso_dataset's default), DSO's default settings; it writes every tracked frame's camera-to-world
# pose with the frame's real timestamp, and the time DSO took for every frame fed.

FROM evalctl/base:bookworm AS build
# evalctl-include: cv-dev.dockerfile
# evalctl-include: apply-patches.dockerfile
WORKDIR /build/src/dso
# CMake must not read or write ~/.cmake/packages. No build type: upstream sets its own flags.
ARG EVALCTL_CMAKE="-DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON -DCMAKE_EXPORT_NO_PACKAGE_REGISTRY=ON -DCMAKE_SHARED_LINKER_FLAGS=-Wl,--as-needed -DCMAKE_EXE_LINKER_FLAGS=-Wl,--as-needed"

# The patches did their work (they fail the build themselves when they do not apply; these greps
# guard against a patch that applied but edits nothing that matters).
RUN set -eu; \
    if grep -rnI --include=CMakeLists.txt --include='*.cmake' -- '-march=native' .; then echo "evalctl: -march=native left (above)" >&2; exit 1; fi; \
    grep -q '"${CMAKE_CXX_FLAGS} ${SSE_FLAGS} -O3 -g -std=c++0x"' CMakeLists.txt; \
    grep -q 'using namespace boost::placeholders;' src/util/IndexThreadReduce.h; \
    if grep -rn 'CV_LOAD_IMAGE_' src; then echo "evalctl: OpenCV 2 imread flags left (above)" >&2; exit 1; fi

# libdso first, in its own layer: headless/ (the main) is copied only after it, so editing the
# main rebuilds the main alone.
RUN cmake -S . -B build ${EVALCTL_CMAKE} -DCMAKE_CXX_FLAGS="${EVALCTL_MARCH}" \
 && grep -q -- "${EVALCTL_MARCH}" build/CMakeCache.txt \
 && make -C build -j"$(nproc)" dso

# evalctl's headless main as a target of DSO's project (include paths of libdso set already),
# linked as upstream links dso_dataset, minus Pangolin. CMake configures again (the cache keeps
# the flags above; libdso's build rules do not change, so nothing of it is compiled again).
COPY headless/ /build/headless/
RUN set -eu; f=CMakeLists.txt; \
    grep -q 'add_library(dso ' "$f" || { echo "evalctl: $f: no add_library(dso ...): upstream changed" >&2; exit 1; }; \
    printf '\n# evalctl: the headless driver (dockerfiles/dso/headless/dso_run.cpp)\nadd_executable(dso_run /build/headless/dso_run.cpp)\ntarget_link_libraries(dso_run dso boost_system cxsparse ${BOOST_THREAD_LIBRARY} ${LIBZIP_LIBRARY} ${OpenCV_LIBS})\n' >> "$f"; \
    grep -q 'add_executable(dso_run /build/headless/dso_run.cpp)' "$f"; \
    cmake -S . -B build; \
    make -C build -j"$(nproc)" dso_run

# Install: the driver (libdso is static), licences beside it (DSO: GPL-3.0; its bundled Sophus
# 0.9a, header-only, compiled in: MIT, the notice in its headers).
ENV EVALCTL_INSTALL=/opt/dso
RUN set -eu; mkdir -p /opt/dso/bin /opt/dso/licences; \
    b=build/bin/dso_run; [ -x "$b" ] || { echo "evalctl: $b was not built" >&2; exit 1; }; \
    cp "$b" /opt/dso/bin/dso_run; strip --strip-debug /opt/dso/bin/dso_run; \
    cp LICENSE /opt/dso/licences/dso-LICENSE; \
    sed -n '1,/^$/p' thirdparty/Sophus/sophus/se3.hpp > /opt/dso/licences/Sophus-NOTICE; \
    grep -q 'Permission is hereby granted' /opt/dso/licences/Sophus-NOTICE
# evalctl-include: runtime-packages.dockerfile

# Runtime: the Debian packages the driver loads (computed above), python3 for the runner.
FROM evalctl/base:bookworm
COPY --from=build /opt/dso/ /opt/dso/
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      python3 $(cat /opt/dso/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* \
 && if ldd /opt/dso/bin/dso_run | grep 'not found'; then echo "evalctl: a runtime library is missing (above)" >&2; exit 1; fi
ENV DSO_RUN=/opt/dso/bin/dso_run
# evalctl-include: runner-layout.dockerfile
COPY runners/dso/ /opt/runner/
RUN chmod 0755 /opt/runner/run && chmod -R a+rX /opt/runner /opt/common /opt/dso
ENTRYPOINT ["/opt/runner/run"]
