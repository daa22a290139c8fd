# ORB-SLAM2 from source: the upstream archive is an asset of algorithms.yaml
# `images: orb_slam2` (fetched into src/ORB_SLAM2); the runner is runners/orb_slam2.
runner: orb_slam2
# The ORB vocabulary evalctl caches on the host, the same `orb_vocabulary` asset the ORB-SLAM3
# entries use (the official ORBvoc.txt when it can be fetched, else a trained one); its bytes
# enter the image tag.
host_files:
  - cache: vocab/ORBvoc.txt
    dest: vocab/ORBvoc.txt
    hint: "run `evalctl vocab ensure` first (fetches the official vocabulary, else trains one)"
