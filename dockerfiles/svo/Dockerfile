# SVO 1.0 (Forster, Pizzoli, Scaramuzza, ICRA 2014): uzh-rpg/rpg_svo with its dependencies
# strasdat/Sophus (the old non-templated one), uzh-rpg/fast and uzh-rpg/rpg_vikit (vikit_common),
# at the commits pinned in algorithms.yaml `images: svo` (fetched by evalctl into src/), on
# evalctl's Debian 12 base. Plain CMake (USE_ROS FALSE), g2o off, built with -DSVO_TRACE as
# upstream sets it. Without ROS SVO has no program that reads a dataset: headless/svo_run.cpp
# (evalctl's, ~230 lines, the loop of svo_ros's benchmark node plus a per-frame stages.txt of
# SVO's stage, quality and feature counts) is built inside SVO's CMake project. SVO keeps the
# parameter defaults of this build (config.cpp's non-ROS branch: grid_size 25, max_n_kfs 0)
# unless the runner passes one. Fixes for gcc 12 / OpenCV 4.6 / Boost 1.74: scripted edits
# below, each followed by a grep that fails the build if it did not happen, and
# headless/svo_compat.h (force-included; see its header); SVO's and vikit's C++ files are not
# edited. The edits stay scripted, not patch files: patches/ holds only .keep (evalctl always
# puts a patches/ folder into the build context).

FROM evalctl/base:bookworm AS build
# evalctl-include: cv-dev.dockerfile
# evalctl-include: apply-patches.dockerfile
COPY headless/ /build/headless/
WORKDIR /build/src
# CMake must not read or write ~/.cmake/packages (export(PACKAGE) in Sophus, fast, vikit).
ARG EVALCTL_CMAKE="-DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON -DCMAKE_EXPORT_NO_PACKAGE_REGISTRY=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_SHARED_LINKER_FLAGS=-Wl,--as-needed -DCMAKE_EXE_LINKER_FLAGS=-Wl,--as-needed"

# Edit 1 — Sophus: SO2's default constructor assigns to std::complex::real()/imag(), which are
# not lvalues in C++11's library ("lvalue required as left operand of assignment", so2.cpp
# lines 32–33): assign the whole complex number instead.
RUN set -eu; f=Sophus/sophus/so2.cpp; \
    grep -qE 'unit_complex_\.real\(\)[[:space:]]*=' "$f" || { echo "evalctl: $f: no real() assignment: upstream changed" >&2; exit 1; }; \
    sed -i -E 's/unit_complex_\.real\(\)[[:space:]]*=[[:space:]]*1(\.0*)?[[:space:]]*;/unit_complex_ = std::complex<double>(1,0);/; /unit_complex_\.imag\(\)[[:space:]]*=[[:space:]]*0(\.0*)?[[:space:]]*;/d' "$f"; \
    if grep -nE 'unit_complex_\.(real|imag)\(\)[[:space:]]*=' "$f"; then echo "evalctl: $f: assignment left (above)" >&2; exit 1; fi; \
    grep -q 'unit_complex_ = std::complex<double>(1,0);' "$f"
RUN cmake -S Sophus -B Sophus/build ${EVALCTL_CMAKE} -DCMAKE_CXX_FLAGS="${EVALCTL_MARCH}" \
 && make -C Sophus/build -j"$(nproc)"

# Edit 2 — fast SETs its own CMAKE_CXX_FLAGS (a -D is ignored) with -Werror; under gcc 12's
# default C++17 `register` is an error. Put -std=c++11 (and the image's -march) at their start.
RUN set -eu; f=fast/CMakeLists.txt; \
    grep -qE '^[[:space:]]*SET\(CMAKE_CXX_FLAGS "' "$f" || { echo "evalctl: $f: no SET(CMAKE_CXX_FLAGS \"...\")" >&2; exit 1; }; \
    sed -i -E "0,/^([[:space:]]*SET\(CMAKE_CXX_FLAGS \")/s//\1-std=c++11 ${EVALCTL_MARCH} /" "$f"; \
    grep -q "SET(CMAKE_CXX_FLAGS \"-std=c++11 ${EVALCTL_MARCH} " "$f"
RUN cmake -S fast -B fast/build ${EVALCTL_CMAKE} && make -C fast/build -j"$(nproc)" fast

# Edit 3 — vikit_common and svo: USE_ROS FALSE (plain CMake, no catkin), -march=native →
# $EVALCTL_MARCH (both SET their CMAKE_CXX_FLAGS with it), and the compat header force-included
# into their targets (appended target_compile_options; their own flags ignore a -D).
RUN set -eu; \
    for f in rpg_vikit/vikit_common/CMakeLists.txt rpg_svo/svo/CMakeLists.txt; do \
      grep -q '^SET(USE_ROS TRUE)' "$f" || { echo "evalctl: $f: no SET(USE_ROS TRUE)" >&2; exit 1; }; \
      grep -q -- '-march=native' "$f" || { echo "evalctl: $f: no -march=native" >&2; exit 1; }; \
      sed -i "s/^SET(USE_ROS TRUE)/SET(USE_ROS FALSE)/; s/-march=native/${EVALCTL_MARCH}/g" "$f"; \
      grep -q '^SET(USE_ROS FALSE)' "$f"; grep -q -- "${EVALCTL_MARCH}" "$f"; \
      if grep -n -- '-march=native' "$f"; then exit 1; fi; \
    done; \
    printf '\n# evalctl: OpenCV 4 / Boost 1.74 compatibility (dockerfiles/svo/headless/svo_compat.h)\ntarget_compile_options(vikit_common PRIVATE -include /build/headless/svo_compat.h)\n' \
      >> rpg_vikit/vikit_common/CMakeLists.txt; \
    printf '\n# evalctl: OpenCV 4 / Boost 1.74 compatibility and the headless driver (dockerfiles/svo/headless)\ntarget_compile_options(svo PRIVATE -include /build/headless/svo_compat.h)\nADD_EXECUTABLE(svo_run /build/headless/svo_run.cpp)\nTARGET_LINK_LIBRARIES(svo_run svo)\ntarget_compile_options(svo_run PRIVATE -include /build/headless/svo_compat.h)\n' \
      >> rpg_svo/svo/CMakeLists.txt; \
    grep -q 'svo_compat.h' rpg_vikit/vikit_common/CMakeLists.txt; grep -q 'ADD_EXECUTABLE(svo_run' rpg_svo/svo/CMakeLists.txt; \
    if grep -rn --include=CMakeLists.txt --include='*.cmake' -- '-march=native' Sophus fast rpg_vikit/vikit_common rpg_svo/svo; then \
      echo "evalctl: -march=native left (above)" >&2; exit 1; fi

RUN cmake -S rpg_vikit/vikit_common -B rpg_vikit/vikit_common/build ${EVALCTL_CMAKE} \
      -DSophus_DIR=/build/src/Sophus/build \
 && make -C rpg_vikit/vikit_common/build -j"$(nproc)" vikit_common \
 && cmake -S rpg_svo/svo -B rpg_svo/svo/build ${EVALCTL_CMAKE} \
      -DSophus_DIR=/build/src/Sophus/build -Dfast_DIR=/build/src/fast/build \
      -Dvikit_common_DIR=/build/src/rpg_vikit/vikit_common/build \
 && make -C rpg_svo/svo/build -j"$(nproc)" svo_run

# Install: the driver and the four shared libraries, licences beside them.
ENV EVALCTL_INSTALL=/opt/svo
RUN set -eu; mkdir -p /opt/svo/bin /opt/svo/lib /opt/svo/licences; \
    cp rpg_svo/svo/bin/svo_run /opt/svo/bin/; \
    for lib in libSophus libfast libvikit_common libsvo; do \
      n=0; for l in $(find Sophus fast rpg_vikit rpg_svo -iname "$lib*.so*" \( -type f -o -type l \)); do cp -a "$l" /opt/svo/lib/; n=$((n+1)); done; \
      [ "$n" -gt 0 ] || [ -n "$(find Sophus fast rpg_vikit rpg_svo -iname "$lib*.a" -type f)" ] \
        || { echo "evalctl: $lib was not built (neither shared nor static)" >&2; exit 1; }; \
    done; \
    for s in rpg_svo rpg_vikit fast Sophus; do for l in LICENSE LICENCE LICENSE.txt COPYING; do \
      [ -f "$s/$l" ] && cp "$s/$l" "/opt/svo/licences/$s-$l"; done; done; true
# evalctl-include: runtime-packages.dockerfile

# Runtime: the Debian packages the binaries load (computed above), python3 for the runner.
FROM evalctl/base:bookworm
COPY --from=build /opt/svo/ /opt/svo/
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      python3 $(cat /opt/svo/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* \
 && echo /opt/svo/lib > /etc/ld.so.conf.d/svo.conf && ldconfig \
 && if ldd /opt/svo/bin/svo_run | grep 'not found'; then echo "evalctl: a runtime library is missing (above)" >&2; exit 1; fi
ENV SVO_RUN=/opt/svo/bin/svo_run
# evalctl-include: runner-layout.dockerfile
COPY runners/svo/ /opt/runner/
RUN chmod 0755 /opt/runner/run && chmod -R a+rX /opt/runner /opt/common /opt/svo
ENTRYPOINT ["/opt/runner/run"]
