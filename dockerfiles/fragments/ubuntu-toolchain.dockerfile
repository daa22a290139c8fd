# Fragment (Ubuntu 18.04 / 20.04): C++ toolchain and the libraries every SLAM build here needs
# (Eigen 3, OpenCV from the distribution, BLAS/LAPACK, GLEW for Pangolin).
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake git pkg-config ca-certificates python3.8 \
      libeigen3-dev libopencv-dev libblas-dev liblapack-dev libboost-all-dev \
      libglew-dev libgl1-mesa-dev libegl1-mesa-dev libepoxy-dev \
 && rm -rf /var/lib/apt/lists/* \
 # The runners need Python ≥ 3.7 (18.04's python3 is 3.6): /usr/local/bin comes first on PATH.
 && ln -sf /usr/bin/python3.8 /usr/local/bin/python3
