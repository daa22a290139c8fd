# Fragment: Python 3 with venv support and the GL/X runtime libraries that
# manylinux wheels bundling Pangolin/OpenCV (pyorbslam3, opencv) load even when
# headless. For images FROM the local base evalctl/base:bookworm (Debian 12,
# debootstrap minbase, python3 3.11): the apt lists are empty in the base, so
# update first; the mirror is the one the base was bootstrapped from.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      python3-venv libgl1 libegl1 libopengl0 libsm6 libice6 libx11-6 libxext6 libgomp1 \
 && rm -rf /var/lib/apt/lists/*
