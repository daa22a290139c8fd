# The built-in ORB-SLAM3 image: the demo engineer's Python runner
# (runners/orb_slam3) over the pyorbslam3 wheel, on the local base image.
# The wheels are downloaded on the host (`pip download`, PyPI is the only
# registry reachable) and pinned here by sha256; the pins match
# runners/orb_slam3/requirements.txt.
runner: orb_slam3
wheels:
  - file: pyorbslam3-0.1.1-cp311-cp311-manylinux_2_28_x86_64.whl
    requirement: pyorbslam3==0.1.1
    sha256: dbbc0ae582b0aec75dd02935b19873dce23c3899e25ee358d58b66c80ea81288
  - file: numpy-2.4.6-cp311-cp311-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl
    requirement: numpy==2.4.6
    sha256: 89cd468399cfd2504718f0ba50e410dca55a170b61a02ad92bb18c8a65186e93
  - file: opencv_python_headless-5.1.0.95-cp37-abi3-manylinux_2_28_x86_64.whl
    requirement: opencv-python-headless==5.1.0.95
    sha256: 7d387d4a64abe0c737440d38b5a90822f9bbcc10c8ce06a35904d6ecf7a2fb30
  - file: pyyaml-6.0.4-cp311-cp311-manylinux2014_x86_64.manylinux_2_17_x86_64.manylinux_2_28_x86_64.whl
    requirement: PyYAML==6.0.4
    sha256: 622aa875fa6533f25fedcffe23079357d65a690d462200afed5d8e9d0e01ebee
# The ORB vocabulary evalctl caches on the host (the official ORBvoc.txt when it
# can be fetched, else a trained one); its bytes enter the image tag.
host_files:
  - cache: vocab/ORBvoc.txt
    dest: vocab/ORBvoc.txt
    hint: "run `evalctl vocab ensure` first (fetches the official vocabulary, else trains one)"
