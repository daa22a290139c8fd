# Fragment: the build-dependency layer every upstream C++ image shares, Debian 12
# packages only, on the local base evalctl/base:bookworm (its apt lists are empty: update first).
# Identical text at the start of every build stage, so the engine's layer cache builds it once
# and the ORB-SLAM2, LSD-SLAM and SVO images share it.
# Portable code: every image builds its libraries and itself with EVALCTL_MARCH (never
# -march=native), so an image runs on every Slurm node and Eigen's alignment agrees across libraries.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config patch ca-certificates \
      libopencv-dev libeigen3-dev libboost-thread-dev libboost-system-dev \
      libsuitesparse-dev libglew-dev libgl1-mesa-dev libx11-dev \
 && rm -rf /var/lib/apt/lists/*
ENV EVALCTL_MARCH=-march=x86-64-v2
