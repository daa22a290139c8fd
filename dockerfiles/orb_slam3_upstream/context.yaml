# ORB-SLAM3 built from source reuses the ORB-SLAM2 runner (same example CLIs
# mono_tum / rgbd_tum and TUM trajectory files; `variant: orb_slam3` adds the
# Camera.type and size keys ORB-SLAM3's settings reader requires).
runner: orb_slam2
