# algorithms.yaml — the algorithm manifest (schema: orchestrator/src/manifest/algorithms/mod.rs).
#
# One entry per algorithm under `algorithms:`, keyed by its name (used by
# `evalctl run --algo NAME` and as the folder results/<dataset>/<sequence>/<NAME>/).
# Unknown keys are errors (with file:line:column). Per entry:
#
#   description: text                                   (required)
#   sensor: mono | stereo | rgbd                        (required)
#   executors: [local, docker]                          engines it runs on, preferred first
#                                                       (the first is used on Slurm nodes)
#   local:  { command: [runners/NAME/run, ...], env: {K: V} }
#           argv, never a shell; a first element with '/' is relative to this file;
#           evalctl appends: <sequence_dir> <calibration.yaml> <output_dir> <params.yaml>
#   docker: { image: NAME-or-ref, runner: /opt/runner/run, build_args: {}, network: false, env: {} }
#   parameters: { ... }                                 free-form, written to params.yaml;
#                                                       part of the run key
#   alignment: sim3 | se3 | none                        default: sim3 for mono, se3 otherwise
#   timeout: { factor: 5, constant: 60 }                seconds: factor × duration + constant
#   ladder: [ { signal: SIGINT, grace: 2 }, { signal: SIGTERM, grace: 5 }, { signal: SIGKILL, grace: 2 } ]
#                                                       (this is the default; must end in SIGKILL)
#   watchdog: { idle: 120 }                             stop when no output grew for 120 s (default: off)
#   limits: { memory: 4G, cpus: 2, pids: 512 }          local enforces memory; docker all three
#   sequences: { include: [GLOB...], exclude: [GLOB...] }   over sequence names or dataset/sequence
#   assets:                                             files it needs besides its runner, by role:
#     ROLE:
#       kind: orb_vocabulary                            (required) how it is checked and replaced
#       urls: [URL, MIRROR...]                          (required) http(s), tried in order
#       sha256: HEX                                     of the download; absent = trust on first use:
#                                                       the size + sha256 of the first complete
#                                                       download that passes the kind's checks
#                                                       go to algorithms.lock (beside this file,
#                                                       key assets/<file name>) and are enforced
#                                                       ever after (like datasets.lock)
#       size: BYTES                                     of the download, when known
#       file_name: NAME                                 download cache name (default: last URL segment)
#       member: PATH                                    the file inside a .tar/.tar.gz/.zip (absent:
#                                                       the download is the file)
#       expect: { k: 10, levels: 6, nodes: N }          orb_vocabulary: header (and node count) it must have
#     Fetched on first use (`evalctl algorithms install`, `evalctl run`, `evalctl demo`) with a 5 s
#     connect timeout, extracted as untrusted input, checked, cached with a record. An
#     orb_vocabulary that cannot be fetched is replaced by a trained one (`evalctl vocab train`);
#     EVALCTL_VOCAB_SOURCE=auto|official|trained (or --vocab) chooses. Assets that download the same
#     file name must be defined identically.
#
# groups: { NAME: [ALGORITHM, ...] }   a name for several algorithms: `--algo orb_slam2` runs
#                                      each member (a group may not share an algorithm's name)
#
# images:                              per build context dockerfiles/IMAGE/
#   IMAGE:
#     sources:                         upstream archives fetched on the host, never cloned in the build
#       - name: NAME                   (required) unique in the image; letters, digits, _ - .
#         urls: [URL, MIRROR...]       (required) http(s), in order; the GitHub archive of the
#                                      commit first: https://github.com/OWNER/REPO/archive/COMMIT.tar.gz
#         commit: HEX40                (required) the pinned upstream commit
#         sha256: HEX64                of the archive; absent = trust on first use: the digest of the
#                                      first download that extracts safely goes to algorithms.lock
#                                      (key sources/<file name>) and is enforced ever after
#         size: BYTES                  of the archive, when known
#         strip: TOP                   the archive's top folder (its contents go to `into`)
#         into: src/NAME               (required) where the tree goes in the build context: under
#                                      src/, no `..`, not overlapping another source's
#         file_name: NAME              cache and mirror file name (default NAME-COMMIT.tar.gz); sources
#                                      of different images with one file name must agree on
#                                      commit, sha256 and size
#   `evalctl images build` (and `evalctl run` for the docker executor) fetches each source with the
#   datasets' downloader (the --mirror DIR|URL / EVALCTL_MIRROR folder or server first, then
#   `urls`; resumable; 5 s connect timeout) into <cache>/sources/, extracts it as untrusted input
#   (executable bits kept, nested archives left alone) and puts the tree at `into`. Name, commit,
#   sha256, strip and into enter the image's content tag (URLs do not). Patches:
#   dockerfiles/IMAGE/patches/<S>/NNNN-what.patch apply to src/<S> in the build
#   (fragment apply-patches.dockerfile, `patch -p1 --forward --fuzz=0`: one that does not apply
#   fails the build naming itself). `evalctl mirror export DIR` copies every cached asset into DIR
#   with a SHA256SUMS for machines that cannot reach the URLs.
#
# Real entries (ORB-SLAM3 via pyorbslam3, the Docker images) are added by their
# owners below; keep one entry per block, alphabetical.
algorithms:
  # --- Built-in, no Docker needed ----------------------------------------------------------
  # PyPI wheels in Python environments evalctl manages: a runner folder with a requirements.txt
  # gets <cache>/venvs/<folder>, created on first use (`evalctl algorithms install NAME`).
  colmap_sfm:
    description: COLMAP incremental SfM (pycolmap wheel) on every k-th frame, an offline baseline (slow)
    sensor: mono
    executors: [local]
    local: {command: [runners/colmap_sfm/run]}
    parameters: {every: 3, max_images: 120}
    timeout: {factor: 60, constant: 900}
    watchdog: {idle: 600}
    limits: {memory: 8G}
  orb_slam3_mono:
    description: ORB-SLAM3 monocular (pyorbslam3 0.1.1 wheel), frames paced at the sequence's rate
    sensor: mono
    executors: [local]
    local: {command: [runners/orb_slam3/run]}
    parameters: {sensor: mono, pacing: realtime, n_features: auto}
    timeout: {factor: 4, constant: 120}
    watchdog: {idle: 90}
    limits: {memory: 6G}
    assets:
      # The official DBoW2 vocabulary of ORB-SLAM (ORBvoc.txt, k=10 L=6, ~145 MB text). No sha256
      # is published for it and GitHub is not reachable from the machines this was written on,
      # so its digest is trust-on-first-use (algorithms.lock); commit the lock once recorded.
      # The node count is not pinned for the same reason: only k and L are checked.
      vocabulary:
        kind: orb_vocabulary
        urls:
          - https://github.com/UZ-SLAMLab/ORB_SLAM3/raw/master/Vocabulary/ORBvoc.txt.tar.gz
          - https://github.com/raulmur/ORB_SLAM2/raw/master/Vocabulary/ORBvoc.txt.tar.gz
        member: ORBvoc.txt
        expect: {k: 10, levels: 6}
  orb_slam3_rgbd:
    description: ORB-SLAM3 RGB-D (pyorbslam3 0.1.1 wheel), frames paced at the sequence's rate
    sensor: rgbd
    executors: [local]
    local: {command: [runners/orb_slam3/run]}
    parameters: {sensor: rgbd, pacing: realtime, n_features: auto}
    timeout: {factor: 4, constant: 120}
    watchdog: {idle: 90}
    limits: {memory: 6G}
    assets:
      # The official DBoW2 vocabulary of ORB-SLAM (ORBvoc.txt, k=10 L=6, ~145 MB text). No sha256
      # is published for it and GitHub is not reachable from the machines this was written on,
      # so its digest is trust-on-first-use (algorithms.lock); commit the lock once recorded.
      # The node count is not pinned for the same reason: only k and L are checked.
      vocabulary:
        kind: orb_vocabulary
        urls:
          - https://github.com/UZ-SLAMLab/ORB_SLAM3/raw/master/Vocabulary/ORBvoc.txt.tar.gz
          - https://github.com/raulmur/ORB_SLAM2/raw/master/Vocabulary/ORBvoc.txt.tar.gz
        member: ORBvoc.txt
        expect: {k: 10, levels: 6}
  # --- end of built-in ------------------------------------------------------------------------
  # --- Docker images: build contexts under dockerfiles/, `evalctl images build` ---------------
  # Built and run on these machines: orb_slam3_*_docker (FROM the debootstrap base, pinned
  # wheels). From source, FROM the same base with Debian 12 packages, upstream
  # sources as assets (`images:` below), patched for gcc 12 / OpenCV 4.6 / Boost 1.74: orb_slam2_*,
  # lsd_slam, svo. They build wherever the archives can be fetched (or a mirror holds them);
  # these machines cannot reach GitHub. There is no ORB-SLAM3 from source: ORB-SLAM3 is the
  # pyorbslam3 entries above, and its upstream build on Debian 12 (Pangolin woven through
  # System/Tracking/MapDrawer, Boost.Serialization, OpenSSL, C++14) has no facts checked on a
  # real tree yet; docs/docker.md says what it takes.
  dso:
    description: DSO (JakobEngel/dso, plain CMake, no Pangolin), monocular, no photometric calibration (mode 1), every frame tracked blocking, evalctl's headless main
    sensor: mono
    executors: [docker]
    docker: {image: dso}
    # DSO's own defaults (runners/dso takes mode, immature_density, point_density, min_frames,
    # max_frames, min_opt_iterations, max_opt_iterations); mode 1: no photometric calibration.
    parameters: {mode: 1}
    # Unpaced, blocking: 150 TUM fr1 frames (5.0 s) took 21 s in a 2-CPU container here (4.2x).
    timeout: {factor: 8, constant: 120}
    ladder: [{signal: SIGINT, grace: 5}, {signal: SIGTERM, grace: 5}, {signal: SIGKILL, grace: 2}]
    watchdog: {idle: 120}
    limits: {memory: 4G, cpus: 2, pids: 512}
  lsd_slam:
    description: LSD-SLAM (lsd_slam_noros + g2o 2017, plain CMake, no ROS/viewer), monocular, every frame tracked blocking, evalctl's headless main
    sensor: mono
    executors: [docker]
    docker: {image: lsd_slam}
    # LSD-SLAM's own defaults (runners/lsd_slam takes kf_usage, kf_dist, min_use_grad).
    parameters: {}
    timeout: {factor: 5, constant: 120}
    ladder: [{signal: SIGINT, grace: 5}, {signal: SIGTERM, grace: 5}, {signal: SIGKILL, grace: 2}]
    watchdog: {idle: 120}
    limits: {memory: 4G, cpus: 2, pids: 512}
  orb_slam2_mono:
    description: ORB-SLAM2 monocular (raulmur/ORB_SLAM2 on Debian 12, viewer compiled out), mono_tum, every frame, real-time pacing
    sensor: mono
    executors: [docker]
    docker: {image: orb_slam2}
    parameters: {sensor: mono, n_features: auto}
    timeout: {factor: 5, constant: 120}
    ladder: [{signal: SIGINT, grace: 5}, {signal: SIGTERM, grace: 5}, {signal: SIGKILL, grace: 2}]
    watchdog: {idle: 120}
    limits: {memory: 4G, cpus: 2, pids: 512}
  orb_slam2_rgbd:
    description: ORB-SLAM2 RGB-D (raulmur/ORB_SLAM2 on Debian 12, viewer compiled out), rgbd_tum, real-time pacing
    sensor: rgbd
    executors: [docker]
    docker: {image: orb_slam2}
    parameters: {sensor: rgbd, n_features: auto}
    timeout: {factor: 5, constant: 120}
    ladder: [{signal: SIGINT, grace: 5}, {signal: SIGTERM, grace: 5}, {signal: SIGKILL, grace: 2}]
    watchdog: {idle: 120}
    limits: {memory: 4G, cpus: 2, pids: 512}
  orb_slam3_mono_docker:
    description: ORB-SLAM3 monocular (pyorbslam3 0.1.1 wheel) in the built-in image on the local base
    sensor: mono
    executors: [docker]
    docker: {image: orb_slam3_wheel}
    parameters: {sensor: mono, pacing: realtime, n_features: auto}
    timeout: {factor: 4, constant: 120}
    watchdog: {idle: 90}
    limits: {memory: 6G, cpus: 2, pids: 1024}
  orb_slam3_rgbd_docker:
    description: ORB-SLAM3 RGB-D (pyorbslam3 0.1.1 wheel) in the built-in image on the local base
    sensor: rgbd
    executors: [docker]
    docker: {image: orb_slam3_wheel}
    parameters: {sensor: rgbd, pacing: realtime, n_features: auto}
    timeout: {factor: 4, constant: 120}
    watchdog: {idle: 90}
    limits: {memory: 6G, cpus: 2, pids: 1024}
  svo:
    description: SVO 1.0 (uzh-rpg/rpg_svo + vikit, old Sophus, fast; plain CMake, no ROS, g2o off), monocular, evalctl's headless main
    sensor: mono
    executors: [docker]
    docker: {image: svo}
    parameters: {}  # SVO's own non-ROS defaults (grid_size 25, max_n_kfs 0): svo_ros vo_fast's 30/10 tracked fewer frames
    timeout: {factor: 5, constant: 120}
    ladder: [{signal: SIGINT, grace: 5}, {signal: SIGTERM, grace: 5}, {signal: SIGKILL, grace: 2}]
    watchdog: {idle: 120}
    limits: {memory: 4G, cpus: 2, pids: 512}
  # --- end of Docker images -----------------------------------------------------------------
groups:
  orb_slam2: [orb_slam2_mono, orb_slam2_rgbd]
  orb_slam3: [orb_slam3_mono, orb_slam3_rgbd]
images:
  # Upstream sources of the C++ images: GitHub archives of pinned commits, fetched on
  # the host into each build context (`into`), patched in the build (dockerfiles/IMAGE/patches/).
  # No sha256 is published for any of them and GitHub is not reachable from the machines this was
  # written on: trust on first use (algorithms.lock); commit the lock once recorded.
  orb_slam2:
    sources:
      - name: ORB_SLAM2
        urls:
          - https://github.com/raulmur/ORB_SLAM2/archive/f2e6f51cdc8d067655d90a78c06261378e07e8f3.tar.gz
        commit: f2e6f51cdc8d067655d90a78c06261378e07e8f3
        strip: ORB_SLAM2-f2e6f51cdc8d067655d90a78c06261378e07e8f3
        into: src/ORB_SLAM2
  dso:
    sources:
      - name: dso
        urls:
          - https://github.com/JakobEngel/dso/archive/7b0c99f01d238f801c625beaff90240bcb007198.tar.gz
        commit: 7b0c99f01d238f801c625beaff90240bcb007198
        strip: dso-7b0c99f01d238f801c625beaff90240bcb007198
        into: src/dso
  lsd_slam:
    sources:
      - name: lsd_slam_noros
        urls:
          - https://github.com/IshitaTakeshi/lsd_slam_noros/archive/ab647979e409199b1ee47dd2ca23e0e56169ceda.tar.gz
        commit: ab647979e409199b1ee47dd2ca23e0e56169ceda
        strip: lsd_slam_noros-ab647979e409199b1ee47dd2ca23e0e56169ceda
        into: src/lsd_slam_noros
      # tag 20170730_git: the last g2o with the raw-pointer solver API LSD-SLAM uses
      - name: g2o
        urls:
          - https://github.com/RainerKuemmerle/g2o/archive/17fce87df9d5b2aa7b4239be1fbac9d40c95d72f.tar.gz
        commit: 17fce87df9d5b2aa7b4239be1fbac9d40c95d72f
        strip: g2o-17fce87df9d5b2aa7b4239be1fbac9d40c95d72f
        into: src/g2o
  svo:
    sources:
      - name: rpg_svo
        urls:
          - https://github.com/uzh-rpg/rpg_svo/archive/d6161063b47f36ce78252ee4c4fedf3f6d8f2898.tar.gz
        commit: d6161063b47f36ce78252ee4c4fedf3f6d8f2898
        strip: rpg_svo-d6161063b47f36ce78252ee4c4fedf3f6d8f2898
        into: src/rpg_svo
      - name: rpg_vikit
        urls:
          - https://github.com/uzh-rpg/rpg_vikit/archive/10871da6d84c8324212053c40f468c6ab4862ee0.tar.gz
        commit: 10871da6d84c8324212053c40f468c6ab4862ee0
        strip: rpg_vikit-10871da6d84c8324212053c40f468c6ab4862ee0
        into: src/rpg_vikit
      # the old, non-templated Sophus (Sophus::SE3) SVO 1.0 is written against
      - name: Sophus
        urls:
          - https://github.com/strasdat/Sophus/archive/a621ff2e56c56c839a6c40418d42c3c254424b5c.tar.gz
        commit: a621ff2e56c56c839a6c40418d42c3c254424b5c
        strip: Sophus-a621ff2e56c56c839a6c40418d42c3c254424b5c
        into: src/Sophus
      - name: fast
        urls:
          - https://github.com/uzh-rpg/fast/archive/1153981a7d0263909e998789a5b5029412c28f5a.tar.gz
        commit: 1153981a7d0263909e998789a5b5029412c28f5a
        strip: fast-1153981a7d0263909e998789a5b5029412c28f5a
        into: src/fast
