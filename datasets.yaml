# datasets.yaml — the dataset manifest of evalctl (schema: orchestrator/src/manifest/datasets.rs).
#
# datasets.<name>:            folder name under <data_root>
#   kind:                     adapter: tum | icl_nuim | euroc | kitti | local | synthetic |
#                             tum_vi | eth3d | bonn | seven_scenes | replica | tartanair
#   aliases:                  other names for the command line (`--dataset tum`); folders and
#                             results keep the dataset's own name
#   cameras.<name>:           published intrinsics (fx fy cx cy, k1 k2 p1 p2 k3, fps, depth_factor)
#   archives.<name>:          archives shared by several sequences: urls (mirrors), sha256?, size?, file_name?
#   sequences[]:              name, tags, camera, and exactly one source:
#                               urls (own archive, mirrors in order) [+ sha256, size, file_name]
#                               from: [{archive, members: [entry prefixes]}]   (shared archives)
#                               path (kind local, relative to this file)   params (kind synthetic)
#                               (path on tum|euroc|kitti: a folder on disk in that native layout)
# Your own sequences go into datasets.local.yaml beside this file (`evalctl datasets add`), which
# every command reads together with this one (names may not collide); this file stays as published.
# No dataset publishes checksums: where sha256 is absent, `evalctl fetch` records size and
# sha256 in datasets.lock (beside this file) on the first complete download and verifies
# against it ever after (trust on first use; `--update-lock` accepts a changed upstream).
datasets:
  tum_rgbd:
    kind: tum
    aliases: [tum]
    description: TUM RGB-D benchmark (Sturm et al., IROS 2012), Kinect v1, 640x480 at 30 Hz, motion-capture ground truth
    licence: CC BY 4.0
    homepage: https://cvg.cit.tum.de/data/datasets/rgbd-dataset
    cameras:
      # Published calibration of the colour cameras (fx fy cx cy, k1 k2 p1 p2 k3).
      freiburg1: {width: 640, height: 480, fx: 517.306408, fy: 516.469215, cx: 318.643040, cy: 255.313989,
                  k1: 0.262383, k2: -0.953104, p1: -0.005358, p2: 0.002628, k3: 1.163314, fps: 30, depth_factor: 5000}
      freiburg2: {width: 640, height: 480, fx: 520.908620, fy: 521.007327, cx: 325.141443, cy: 249.701764,
                  k1: 0.231222, k2: -0.784899, p1: -0.003257, p2: -0.000105, k3: 0.917205, fps: 30, depth_factor: 5000}
      # freiburg3 images are already undistorted: no distortion.
      freiburg3: {width: 640, height: 480, fx: 535.4, fy: 539.2, cx: 320.1, cy: 247.6, fps: 30, depth_factor: 5000}
    sequences:
      - name: rgbd_dataset_freiburg1_xyz
        camera: freiburg1
        tags: [testing]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_xyz.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_xyz.tgz
      - name: rgbd_dataset_freiburg1_rpy
        camera: freiburg1
        tags: [testing]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_rpy.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_rpy.tgz
      - name: rgbd_dataset_freiburg1_360
        camera: freiburg1
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_360.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_360.tgz
      - name: rgbd_dataset_freiburg1_floor
        camera: freiburg1
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_floor.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_floor.tgz
      - name: rgbd_dataset_freiburg1_desk
        camera: freiburg1
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_desk.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_desk.tgz
      - name: rgbd_dataset_freiburg1_desk2
        camera: freiburg1
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_desk2.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_desk2.tgz
      - name: rgbd_dataset_freiburg1_room
        camera: freiburg1
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_room.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_room.tgz
      - name: rgbd_dataset_freiburg1_plant
        camera: freiburg1
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_plant.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_plant.tgz
      - name: rgbd_dataset_freiburg1_teddy
        camera: freiburg1
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_teddy.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_teddy.tgz
      - name: rgbd_dataset_freiburg2_xyz
        camera: freiburg2
        tags: [testing]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_xyz.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_xyz.tgz
      - name: rgbd_dataset_freiburg2_rpy
        camera: freiburg2
        tags: [testing]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_rpy.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_rpy.tgz
      - name: rgbd_dataset_freiburg2_360_hemisphere
        camera: freiburg2
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_360_hemisphere.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_360_hemisphere.tgz
      - name: rgbd_dataset_freiburg2_360_kidnap
        camera: freiburg2
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_360_kidnap.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_360_kidnap.tgz
      - name: rgbd_dataset_freiburg2_desk
        camera: freiburg2
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_desk.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_desk.tgz
      - name: rgbd_dataset_freiburg2_desk_with_person
        camera: freiburg2
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_desk_with_person.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_desk_with_person.tgz
      - name: rgbd_dataset_freiburg2_large_no_loop
        camera: freiburg2
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_large_no_loop.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_large_no_loop.tgz
      - name: rgbd_dataset_freiburg2_large_with_loop
        camera: freiburg2
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_large_with_loop.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_large_with_loop.tgz
      - name: rgbd_dataset_freiburg2_pioneer_360
        camera: freiburg2
        tags: [robot]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_pioneer_360.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_pioneer_360.tgz
      - name: rgbd_dataset_freiburg2_pioneer_slam
        camera: freiburg2
        tags: [robot]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_pioneer_slam.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_pioneer_slam.tgz
      - name: rgbd_dataset_freiburg2_pioneer_slam2
        camera: freiburg2
        tags: [robot]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_pioneer_slam2.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_pioneer_slam2.tgz
      - name: rgbd_dataset_freiburg2_pioneer_slam3
        camera: freiburg2
        tags: [robot]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_pioneer_slam3.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_pioneer_slam3.tgz
      - name: rgbd_dataset_freiburg2_coke
        camera: freiburg2
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_coke.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_coke.tgz
      - name: rgbd_dataset_freiburg2_dishes
        camera: freiburg2
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_dishes.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_dishes.tgz
      - name: rgbd_dataset_freiburg2_flowerbouquet
        camera: freiburg2
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_flowerbouquet.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_flowerbouquet.tgz
      - name: rgbd_dataset_freiburg2_flowerbouquet_brownbackground
        camera: freiburg2
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_flowerbouquet_brownbackground.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_flowerbouquet_brownbackground.tgz
      - name: rgbd_dataset_freiburg2_metallic_sphere
        camera: freiburg2
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_metallic_sphere.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_metallic_sphere.tgz
      - name: rgbd_dataset_freiburg2_metallic_sphere2
        camera: freiburg2
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_metallic_sphere2.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg2/rgbd_dataset_freiburg2_metallic_sphere2.tgz
      - name: rgbd_dataset_freiburg3_long_office_household
        camera: freiburg3
        tags: [handheld]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_long_office_household.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_long_office_household.tgz
      - name: rgbd_dataset_freiburg3_nostructure_notexture_far
        camera: freiburg3
        tags: [structure_texture]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_notexture_far.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_notexture_far.tgz
      - name: rgbd_dataset_freiburg3_nostructure_notexture_near_withloop
        camera: freiburg3
        tags: [structure_texture]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_notexture_near_withloop.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_notexture_near_withloop.tgz
      - name: rgbd_dataset_freiburg3_nostructure_texture_far
        camera: freiburg3
        tags: [structure_texture]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_texture_far.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_texture_far.tgz
      - name: rgbd_dataset_freiburg3_nostructure_texture_near_withloop
        camera: freiburg3
        tags: [structure_texture]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_texture_near_withloop.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_texture_near_withloop.tgz
      - name: rgbd_dataset_freiburg3_structure_notexture_far
        camera: freiburg3
        tags: [structure_texture]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_notexture_far.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_notexture_far.tgz
      - name: rgbd_dataset_freiburg3_structure_notexture_near
        camera: freiburg3
        tags: [structure_texture]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_notexture_near.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_notexture_near.tgz
      - name: rgbd_dataset_freiburg3_structure_texture_far
        camera: freiburg3
        tags: [structure_texture]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_texture_far.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_texture_far.tgz
      - name: rgbd_dataset_freiburg3_structure_texture_near
        camera: freiburg3
        tags: [structure_texture]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_texture_near.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_texture_near.tgz
      - name: rgbd_dataset_freiburg3_sitting_static
        camera: freiburg3
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_static.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_static.tgz
      - name: rgbd_dataset_freiburg3_sitting_xyz
        camera: freiburg3
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_xyz.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_xyz.tgz
      - name: rgbd_dataset_freiburg3_sitting_halfsphere
        camera: freiburg3
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_halfsphere.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_halfsphere.tgz
      - name: rgbd_dataset_freiburg3_sitting_rpy
        camera: freiburg3
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_rpy.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_rpy.tgz
      - name: rgbd_dataset_freiburg3_walking_static
        camera: freiburg3
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_static.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_static.tgz
      - name: rgbd_dataset_freiburg3_walking_xyz
        camera: freiburg3
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_xyz.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_xyz.tgz
      - name: rgbd_dataset_freiburg3_walking_halfsphere
        camera: freiburg3
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_halfsphere.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_halfsphere.tgz
      - name: rgbd_dataset_freiburg3_walking_rpy
        camera: freiburg3
        tags: [dynamic]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_rpy.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_rpy.tgz
      - name: rgbd_dataset_freiburg3_cabinet
        camera: freiburg3
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_cabinet.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_cabinet.tgz
      - name: rgbd_dataset_freiburg3_large_cabinet
        camera: freiburg3
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_large_cabinet.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_large_cabinet.tgz
      - name: rgbd_dataset_freiburg3_teddy
        camera: freiburg3
        tags: [object_reconstruction]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_teddy.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_teddy.tgz
      # Validation archives (ground truth withheld for the online benchmark) unpack into
      # a folder named *_secret; the tum adapter handles that. Listed for freiburg3.
      - name: rgbd_dataset_freiburg3_long_office_household_validation
        camera: freiburg3
        tags: [handheld, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_long_office_household_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_long_office_household_validation.tgz
      - name: rgbd_dataset_freiburg3_nostructure_notexture_far_validation
        camera: freiburg3
        tags: [structure_texture, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_notexture_far_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_notexture_far_validation.tgz
      - name: rgbd_dataset_freiburg3_nostructure_notexture_near_withloop_validation
        camera: freiburg3
        tags: [structure_texture, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_notexture_near_withloop_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_notexture_near_withloop_validation.tgz
      - name: rgbd_dataset_freiburg3_nostructure_texture_far_validation
        camera: freiburg3
        tags: [structure_texture, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_texture_far_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_texture_far_validation.tgz
      - name: rgbd_dataset_freiburg3_nostructure_texture_near_withloop_validation
        camera: freiburg3
        tags: [structure_texture, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_texture_near_withloop_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_nostructure_texture_near_withloop_validation.tgz
      - name: rgbd_dataset_freiburg3_structure_notexture_far_validation
        camera: freiburg3
        tags: [structure_texture, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_notexture_far_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_notexture_far_validation.tgz
      - name: rgbd_dataset_freiburg3_structure_notexture_near_validation
        camera: freiburg3
        tags: [structure_texture, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_notexture_near_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_notexture_near_validation.tgz
      - name: rgbd_dataset_freiburg3_structure_texture_far_validation
        camera: freiburg3
        tags: [structure_texture, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_texture_far_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_texture_far_validation.tgz
      - name: rgbd_dataset_freiburg3_structure_texture_near_validation
        camera: freiburg3
        tags: [structure_texture, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_texture_near_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_structure_texture_near_validation.tgz
      - name: rgbd_dataset_freiburg3_sitting_static_validation
        camera: freiburg3
        tags: [dynamic, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_static_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_static_validation.tgz
      - name: rgbd_dataset_freiburg3_sitting_xyz_validation
        camera: freiburg3
        tags: [dynamic, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_xyz_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_xyz_validation.tgz
      - name: rgbd_dataset_freiburg3_sitting_halfsphere_validation
        camera: freiburg3
        tags: [dynamic, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_halfsphere_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_halfsphere_validation.tgz
      - name: rgbd_dataset_freiburg3_sitting_rpy_validation
        camera: freiburg3
        tags: [dynamic, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_rpy_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_sitting_rpy_validation.tgz
      - name: rgbd_dataset_freiburg3_walking_static_validation
        camera: freiburg3
        tags: [dynamic, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_static_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_static_validation.tgz
      - name: rgbd_dataset_freiburg3_walking_xyz_validation
        camera: freiburg3
        tags: [dynamic, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_xyz_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_xyz_validation.tgz
      - name: rgbd_dataset_freiburg3_walking_halfsphere_validation
        camera: freiburg3
        tags: [dynamic, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_halfsphere_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_halfsphere_validation.tgz
      - name: rgbd_dataset_freiburg3_walking_rpy_validation
        camera: freiburg3
        tags: [dynamic, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_rpy_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_rpy_validation.tgz
      - name: rgbd_dataset_freiburg3_cabinet_validation
        camera: freiburg3
        tags: [object_reconstruction, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_cabinet_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_cabinet_validation.tgz
      - name: rgbd_dataset_freiburg3_large_cabinet_validation
        camera: freiburg3
        tags: [object_reconstruction, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_large_cabinet_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_large_cabinet_validation.tgz
      - name: rgbd_dataset_freiburg3_teddy_validation
        camera: freiburg3
        tags: [object_reconstruction, validation]
        urls:
          - https://cvg.cit.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_teddy_validation.tgz
          - https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_teddy_validation.tgz
  icl_nuim:
    kind: icl_nuim
    aliases: [icl]
    description: ICL-NUIM synthetic RGB-D (Handa et al., ICRA 2014), TUM-compatible *_frei_png archives
    licence: CC BY 3.0
    homepage: https://www.doc.ic.ac.uk/~ahanda/VaFRIC/iclnuim.html
    cameras:
      # fy is negative as published (the renderer's y axis points up).
      icl: {width: 640, height: 480, fx: 481.20, fy: -480.00, cx: 319.5, cy: 239.5, fps: 30, depth_factor: 5000}
    # The *_frei_png archives hold rgb/, depth/ (named by frame index) and associations.txt;
    # the ground truth (*.gt.freiburg, first column = frame index) is published separately.
    archives:
      livingRoom0_gt: {urls: [https://www.doc.ic.ac.uk/~ahanda/VaFRIC/livingRoom0.gt.freiburg]}
      living_room_traj0_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/living_room_traj0_frei_png.tar.gz]}
      living_room_traj0n_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/living_room_traj0n_frei_png.tar.gz]}
      livingRoom1_gt: {urls: [https://www.doc.ic.ac.uk/~ahanda/VaFRIC/livingRoom1.gt.freiburg]}
      living_room_traj1_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/living_room_traj1_frei_png.tar.gz]}
      living_room_traj1n_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/living_room_traj1n_frei_png.tar.gz]}
      livingRoom2_gt: {urls: [https://www.doc.ic.ac.uk/~ahanda/VaFRIC/livingRoom2.gt.freiburg]}
      living_room_traj2_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/living_room_traj2_frei_png.tar.gz]}
      living_room_traj2n_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/living_room_traj2n_frei_png.tar.gz]}
      livingRoom3_gt: {urls: [https://www.doc.ic.ac.uk/~ahanda/VaFRIC/livingRoom3.gt.freiburg]}
      living_room_traj3_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/living_room_traj3_frei_png.tar.gz]}
      living_room_traj3n_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/living_room_traj3n_frei_png.tar.gz]}
      traj0_gt: {urls: [https://www.doc.ic.ac.uk/~ahanda/VaFRIC/traj0.gt.freiburg]}
      traj0_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/traj0_frei_png.tar.gz]}
      traj0n_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/traj0n_frei_png.tar.gz]}
      traj1_gt: {urls: [https://www.doc.ic.ac.uk/~ahanda/VaFRIC/traj1.gt.freiburg]}
      traj1_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/traj1_frei_png.tar.gz]}
      traj1n_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/traj1n_frei_png.tar.gz]}
      traj2_gt: {urls: [https://www.doc.ic.ac.uk/~ahanda/VaFRIC/traj2.gt.freiburg]}
      traj2_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/traj2_frei_png.tar.gz]}
      traj2n_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/traj2n_frei_png.tar.gz]}
      traj3_gt: {urls: [https://www.doc.ic.ac.uk/~ahanda/VaFRIC/traj3.gt.freiburg]}
      traj3_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/traj3_frei_png.tar.gz]}
      traj3n_frei_png: {urls: [https://www.doc.ic.ac.uk/~ahanda/traj3n_frei_png.tar.gz]}
    sequences:
      - name: living_room_traj0_frei_png
        camera: icl
        tags: [living_room]
        from: [{archive: living_room_traj0_frei_png}, {archive: livingRoom0_gt}]
      - name: living_room_traj0n_frei_png
        camera: icl
        tags: [living_room, noisy]
        from: [{archive: living_room_traj0n_frei_png}, {archive: livingRoom0_gt}]
      - name: living_room_traj1_frei_png
        camera: icl
        tags: [living_room]
        from: [{archive: living_room_traj1_frei_png}, {archive: livingRoom1_gt}]
      - name: living_room_traj1n_frei_png
        camera: icl
        tags: [living_room, noisy]
        from: [{archive: living_room_traj1n_frei_png}, {archive: livingRoom1_gt}]
      - name: living_room_traj2_frei_png
        camera: icl
        tags: [living_room]
        from: [{archive: living_room_traj2_frei_png}, {archive: livingRoom2_gt}]
      - name: living_room_traj2n_frei_png
        camera: icl
        tags: [living_room, noisy]
        from: [{archive: living_room_traj2n_frei_png}, {archive: livingRoom2_gt}]
      - name: living_room_traj3_frei_png
        camera: icl
        tags: [living_room]
        from: [{archive: living_room_traj3_frei_png}, {archive: livingRoom3_gt}]
      - name: living_room_traj3n_frei_png
        camera: icl
        tags: [living_room, noisy]
        from: [{archive: living_room_traj3n_frei_png}, {archive: livingRoom3_gt}]
      - name: traj0_frei_png
        camera: icl
        tags: [office]
        from: [{archive: traj0_frei_png}, {archive: traj0_gt}]
      - name: traj0n_frei_png
        camera: icl
        tags: [office, noisy]
        from: [{archive: traj0n_frei_png}, {archive: traj0_gt}]
      - name: traj1_frei_png
        camera: icl
        tags: [office]
        from: [{archive: traj1_frei_png}, {archive: traj1_gt}]
      - name: traj1n_frei_png
        camera: icl
        tags: [office, noisy]
        from: [{archive: traj1n_frei_png}, {archive: traj1_gt}]
      - name: traj2_frei_png
        camera: icl
        tags: [office]
        from: [{archive: traj2_frei_png}, {archive: traj2_gt}]
      - name: traj2n_frei_png
        camera: icl
        tags: [office, noisy]
        from: [{archive: traj2n_frei_png}, {archive: traj2_gt}]
      - name: traj3_frei_png
        camera: icl
        tags: [office]
        from: [{archive: traj3_frei_png}, {archive: traj3_gt}]
      - name: traj3n_frei_png
        camera: icl
        tags: [office, noisy]
        from: [{archive: traj3n_frei_png}, {archive: traj3_gt}]
  euroc:
    kind: euroc
    description: EuRoC MAV (Burri et al., IJRR 2016), stereo 752x480 grey at 20 Hz + IMU; ground truth is the body (IMU) frame
    licence: CC BY 4.0 (ETH Research Collection)
    homepage: https://projects.asl.ethz.ch/datasets/euroc-mav/
    # One zip per room from the ETH Research Collection; inside, <room>/<seq>/<seq>.zip (zip in zip).
    # The old per-sequence URLs under robotics.ethz.ch/~asl-datasets are reported dead.
    archives:
      machine_hall:
        urls: [https://www.research-collection.ethz.ch/server/api/core/bitstreams/7b2419c1-62b5-4714-b7f8-485e5fe3e5fe/content]
        size: 12683729426
        file_name: machine_hall.zip
      vicon_room1:
        urls: [https://www.research-collection.ethz.ch/server/api/core/bitstreams/02ecda9a-298f-498b-970c-b7c44334d880/content]
        size: 6042263426
        file_name: vicon_room1.zip
      vicon_room2:
        urls: [https://www.research-collection.ethz.ch/server/api/core/bitstreams/ea12bc01-3677-4b4c-853d-87c7870b8c44/content]
        file_name: vicon_room2.zip
    sequences:
      - name: MH_01_easy
        tags: [machine_hall, easy]
        from: [{archive: machine_hall, members: [machine_hall/MH_01_easy/MH_01_easy.zip]}]
      - name: MH_02_easy
        tags: [machine_hall, easy]
        from: [{archive: machine_hall, members: [machine_hall/MH_02_easy/MH_02_easy.zip]}]
      - name: MH_03_medium
        tags: [machine_hall, medium]
        from: [{archive: machine_hall, members: [machine_hall/MH_03_medium/MH_03_medium.zip]}]
      - name: MH_04_difficult
        tags: [machine_hall, difficult]
        from: [{archive: machine_hall, members: [machine_hall/MH_04_difficult/MH_04_difficult.zip]}]
      - name: MH_05_difficult
        tags: [machine_hall, difficult]
        from: [{archive: machine_hall, members: [machine_hall/MH_05_difficult/MH_05_difficult.zip]}]
      - name: V1_01_easy
        tags: [vicon_room1, easy]
        from: [{archive: vicon_room1, members: [vicon_room1/V1_01_easy/V1_01_easy.zip]}]
      - name: V1_02_medium
        tags: [vicon_room1, medium]
        from: [{archive: vicon_room1, members: [vicon_room1/V1_02_medium/V1_02_medium.zip]}]
      - name: V1_03_difficult
        tags: [vicon_room1, difficult]
        from: [{archive: vicon_room1, members: [vicon_room1/V1_03_difficult/V1_03_difficult.zip]}]
      - name: V2_01_easy
        tags: [vicon_room2, easy]
        from: [{archive: vicon_room2, members: [vicon_room2/V2_01_easy/V2_01_easy.zip]}]
      - name: V2_02_medium
        tags: [vicon_room2, medium]
        from: [{archive: vicon_room2, members: [vicon_room2/V2_02_medium/V2_02_medium.zip]}]
      - name: V2_03_difficult
        tags: [vicon_room2, difficult]
        from: [{archive: vicon_room2, members: [vicon_room2/V2_03_difficult/V2_03_difficult.zip]}]
  kitti:
    kind: kitti
    description: KITTI odometry (Geiger et al., CVPR 2012), left grey camera (image_0), ~1241x376 at 10 Hz
    licence: CC BY-NC-SA 3.0
    homepage: https://www.cvlibs.net/datasets/kitti/eval_odometry.php
    archives:
      gray:   {urls: [https://s3.eu-central-1.amazonaws.com/avg-kitti/data_odometry_gray.zip]}
      poses:  {urls: [https://s3.eu-central-1.amazonaws.com/avg-kitti/data_odometry_poses.zip]}
    sequences:
      - name: "00"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/00/]}, {archive: poses, members: [dataset/poses/00.txt]}]
      - name: "01"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/01/]}, {archive: poses, members: [dataset/poses/01.txt]}]
      - name: "02"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/02/]}, {archive: poses, members: [dataset/poses/02.txt]}]
      - name: "03"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/03/]}, {archive: poses, members: [dataset/poses/03.txt]}]
      - name: "04"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/04/]}, {archive: poses, members: [dataset/poses/04.txt]}]
      - name: "05"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/05/]}, {archive: poses, members: [dataset/poses/05.txt]}]
      - name: "06"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/06/]}, {archive: poses, members: [dataset/poses/06.txt]}]
      - name: "07"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/07/]}, {archive: poses, members: [dataset/poses/07.txt]}]
      - name: "08"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/08/]}, {archive: poses, members: [dataset/poses/08.txt]}]
      - name: "09"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/09/]}, {archive: poses, members: [dataset/poses/09.txt]}]
      - name: "10"
        tags: [groundtruth]
        from: [{archive: gray, members: [dataset/sequences/10/]}, {archive: poses, members: [dataset/poses/10.txt]}]
      - name: "11"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/11/]}]
      - name: "12"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/12/]}]
      - name: "13"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/13/]}]
      - name: "14"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/14/]}]
      - name: "15"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/15/]}]
      - name: "16"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/16/]}]
      - name: "17"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/17/]}]
      - name: "18"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/18/]}]
      - name: "19"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/19/]}]
      - name: "20"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/20/]}]
      - name: "21"
        tags: [test_split]
        from: [{archive: gray, members: [dataset/sequences/21/]}]
  # --- TUM-VI, ETH3D, Bonn, 7-Scenes, Replica, TartanAir. None of these URLs could be fetched from
  # --- the machine they were written on (no route to the hosts); docs/datasets.md says where each
  # --- was taken from.
  tum_vi:
    kind: tum_vi
    aliases: [tumvi]
    description: TUM-VI (Schubert et al., IROS 2018), 512x512 16-bit grey equidistant fisheye stereo at 20 Hz + IMU, EuRoC-format export; ground truth is the IMU (body) frame, in the mocap room only
    licence: CC BY 4.0
    homepage: https://cvg.cit.tum.de/data/datasets/visual-inertial-dataset
    # One tar per sequence (mav0/{cam0,cam1,imu0,mocap0}/, dso/camchain.yaml); cdn3 and cdn2 are mirrors.
    sequences:
      - name: dataset-corridor1_512_16
        tags: [corridor]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor1_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor1_512_16.tar
      - name: dataset-corridor2_512_16
        tags: [corridor]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor2_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor2_512_16.tar
      - name: dataset-corridor3_512_16
        tags: [corridor]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor3_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor3_512_16.tar
      - name: dataset-corridor4_512_16
        tags: [corridor]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor4_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor4_512_16.tar
      - name: dataset-corridor5_512_16
        tags: [corridor]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor5_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor5_512_16.tar
      - name: dataset-magistrale1_512_16
        tags: [magistrale]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale1_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale1_512_16.tar
      - name: dataset-magistrale2_512_16
        tags: [magistrale]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale2_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale2_512_16.tar
      - name: dataset-magistrale3_512_16
        tags: [magistrale]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale3_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale3_512_16.tar
      - name: dataset-magistrale4_512_16
        tags: [magistrale]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale4_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale4_512_16.tar
      - name: dataset-magistrale5_512_16
        tags: [magistrale]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale5_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale5_512_16.tar
      - name: dataset-magistrale6_512_16
        tags: [magistrale]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale6_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-magistrale6_512_16.tar
      - name: dataset-outdoors1_512_16
        tags: [outdoors]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors1_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors1_512_16.tar
      - name: dataset-outdoors2_512_16
        tags: [outdoors]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors2_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors2_512_16.tar
      - name: dataset-outdoors3_512_16
        tags: [outdoors]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors3_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors3_512_16.tar
      - name: dataset-outdoors4_512_16
        tags: [outdoors]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors4_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors4_512_16.tar
      - name: dataset-outdoors5_512_16
        tags: [outdoors]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors5_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors5_512_16.tar
      - name: dataset-outdoors6_512_16
        tags: [outdoors]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors6_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors6_512_16.tar
      - name: dataset-outdoors7_512_16
        tags: [outdoors]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors7_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors7_512_16.tar
      - name: dataset-outdoors8_512_16
        tags: [outdoors]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors8_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-outdoors8_512_16.tar
      - name: dataset-room1_512_16
        tags: [room]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room1_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room1_512_16.tar
      - name: dataset-room2_512_16
        tags: [room]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room2_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room2_512_16.tar
      - name: dataset-room3_512_16
        tags: [room]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room3_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room3_512_16.tar
      - name: dataset-room4_512_16
        tags: [room]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room4_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room4_512_16.tar
      - name: dataset-room5_512_16
        tags: [room]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room5_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room5_512_16.tar
      - name: dataset-room6_512_16
        tags: [room]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room6_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-room6_512_16.tar
      - name: dataset-slides1_512_16
        tags: [slides]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-slides1_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-slides1_512_16.tar
      - name: dataset-slides2_512_16
        tags: [slides]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-slides2_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-slides2_512_16.tar
      - name: dataset-slides3_512_16
        tags: [slides]
        urls:
          - https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-slides3_512_16.tar
          - https://cdn2.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-slides3_512_16.tar
  eth3d:
    kind: eth3d
    aliases: [eth3d_slam]
    description: ETH3D SLAM benchmark (Schops et al., CVPR 2019), global-shutter RGB-D, undistorted, ~27 Hz; test sequences have no public ground truth
    licence: CC BY-NC-SA 4.0
    homepage: https://www.eth3d.net/slam_datasets
    # <sequence>_rgbd.zip holds <sequence>/{rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt, calibration.txt}.
    sequences:
      - {name: cables_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/cables_1_rgbd.zip]}
      - {name: cables_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/cables_2_rgbd.zip]}
      - {name: cables_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/cables_3_rgbd.zip]}
      - {name: camera_shake_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/camera_shake_1_rgbd.zip]}
      - {name: camera_shake_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/camera_shake_2_rgbd.zip]}
      - {name: camera_shake_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/camera_shake_3_rgbd.zip]}
      - {name: ceiling_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/ceiling_1_rgbd.zip]}
      - {name: ceiling_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/ceiling_2_rgbd.zip]}
      - {name: desk_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/desk_3_rgbd.zip]}
      - {name: desk_changing_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/desk_changing_1_rgbd.zip]}
      - {name: einstein_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/einstein_1_rgbd.zip]}
      - {name: einstein_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/einstein_2_rgbd.zip]}
      - {name: einstein_flashlight, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/einstein_flashlight_rgbd.zip]}
      - {name: einstein_global_light_changes_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/einstein_global_light_changes_1_rgbd.zip]}
      - {name: einstein_global_light_changes_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/einstein_global_light_changes_2_rgbd.zip]}
      - {name: einstein_global_light_changes_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/einstein_global_light_changes_3_rgbd.zip]}
      - {name: kidnap_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/kidnap_1_rgbd.zip]}
      - {name: large_loop_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/large_loop_1_rgbd.zip]}
      - {name: mannequin_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_1_rgbd.zip]}
      - {name: mannequin_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_3_rgbd.zip]}
      - {name: mannequin_4, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_4_rgbd.zip]}
      - {name: mannequin_5, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_5_rgbd.zip]}
      - {name: mannequin_7, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_7_rgbd.zip]}
      - {name: mannequin_face_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_face_1_rgbd.zip]}
      - {name: mannequin_face_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_face_2_rgbd.zip]}
      - {name: mannequin_face_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_face_3_rgbd.zip]}
      - {name: mannequin_head, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/mannequin_head_rgbd.zip]}
      - {name: motion_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/motion_1_rgbd.zip]}
      - {name: planar_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/planar_2_rgbd.zip]}
      - {name: planar_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/planar_3_rgbd.zip]}
      - {name: plant_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/plant_1_rgbd.zip]}
      - {name: plant_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/plant_2_rgbd.zip]}
      - {name: plant_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/plant_3_rgbd.zip]}
      - {name: plant_4, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/plant_4_rgbd.zip]}
      - {name: plant_5, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/plant_5_rgbd.zip]}
      - {name: plant_scene_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/plant_scene_1_rgbd.zip]}
      - {name: plant_scene_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/plant_scene_2_rgbd.zip]}
      - {name: plant_scene_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/plant_scene_3_rgbd.zip]}
      - {name: reflective_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/reflective_1_rgbd.zip]}
      - {name: repetitive, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/repetitive_rgbd.zip]}
      - {name: sfm_bench, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sfm_bench_rgbd.zip]}
      - {name: sfm_garden, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sfm_garden_rgbd.zip]}
      - {name: sfm_house_loop, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sfm_house_loop_rgbd.zip]}
      - {name: sfm_lab_room_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sfm_lab_room_1_rgbd.zip]}
      - {name: sfm_lab_room_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sfm_lab_room_2_rgbd.zip]}
      - {name: sofa_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sofa_1_rgbd.zip]}
      - {name: sofa_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sofa_2_rgbd.zip]}
      - {name: sofa_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sofa_3_rgbd.zip]}
      - {name: sofa_4, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sofa_4_rgbd.zip]}
      - {name: sofa_shake, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/sofa_shake_rgbd.zip]}
      - {name: table_3, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/table_3_rgbd.zip]}
      - {name: table_4, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/table_4_rgbd.zip]}
      - {name: table_7, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/table_7_rgbd.zip]}
      - {name: vicon_light_1, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/vicon_light_1_rgbd.zip]}
      - {name: vicon_light_2, tags: [training], urls: [https://www.eth3d.net/data/slam/datasets/vicon_light_2_rgbd.zip]}
      - {name: boxes, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/boxes_rgbd.zip]}
      - {name: buddha, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/buddha_rgbd.zip]}
      - {name: cables_4, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/cables_4_rgbd.zip]}
      - {name: cables_5, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/cables_5_rgbd.zip]}
      - {name: desk_1, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/desk_1_rgbd.zip]}
      - {name: desk_2, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/desk_2_rgbd.zip]}
      - {name: desk_changing_2, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/desk_changing_2_rgbd.zip]}
      - {name: desk_global_light_changes, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/desk_global_light_changes_rgbd.zip]}
      - {name: desk_ir_light, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/desk_ir_light_rgbd.zip]}
      - {name: dino, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/dino_rgbd.zip]}
      - {name: drone, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/drone_rgbd.zip]}
      - {name: foreground_occlusion, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/foreground_occlusion_rgbd.zip]}
      - {name: helmet, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/helmet_rgbd.zip]}
      - {name: kidnap_2, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/kidnap_2_rgbd.zip]}
      - {name: lamp, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/lamp_rgbd.zip]}
      - {name: large_loop_2, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/large_loop_2_rgbd.zip]}
      - {name: large_loop_3, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/large_loop_3_rgbd.zip]}
      - {name: large_non_loop, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/large_non_loop_rgbd.zip]}
      - {name: motion_2, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/motion_2_rgbd.zip]}
      - {name: motion_3, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/motion_3_rgbd.zip]}
      - {name: motion_4, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/motion_4_rgbd.zip]}
      - {name: planar_1, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/planar_1_rgbd.zip]}
      - {name: reflective_2, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/reflective_2_rgbd.zip]}
      - {name: scale_change, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/scale_change_rgbd.zip]}
      - {name: table_1, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/table_1_rgbd.zip]}
      - {name: table_2, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/table_2_rgbd.zip]}
      - {name: table_5, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/table_5_rgbd.zip]}
      - {name: table_6, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/table_6_rgbd.zip]}
      - {name: table_global_light_changes, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/table_global_light_changes_rgbd.zip]}
      - {name: table_local_light_changes, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/table_local_light_changes_rgbd.zip]}
      - {name: table_scene, tags: [test], urls: [https://www.eth3d.net/data/slam/datasets/table_scene_rgbd.zip]}
  bonn_rgbd:
    kind: bonn
    aliases: [bonn]
    description: Bonn RGB-D Dynamic (Palazzolo et al., IROS 2019), ASUS Xtion 640x480 at 30 Hz in TUM format, OptiTrack ground truth; 24 dynamic + 2 static sequences
    licence: not stated by the publisher (academic use)
    homepage: https://www.ipb.uni-bonn.de/data/rgbd-dynamic-dataset/
    cameras:
      # The published calibration of the Xtion's colour camera (fx fy cx cy, k1 k2 p1 p2 k3).
      bonn: {width: 640, height: 480, fx: 542.822841, fy: 542.576870, cx: 315.593520, cy: 237.756098,
             k1: 0.039903, k2: -0.099343, p1: -0.000730, p2: -0.000144, k3: 0.0, fps: 30, depth_factor: 5000}
    sequences:
      - {name: rgbd_bonn_balloon, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_balloon.zip]}
      - {name: rgbd_bonn_balloon2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_balloon2.zip]}
      - {name: rgbd_bonn_balloon_tracking, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_balloon_tracking.zip]}
      - {name: rgbd_bonn_balloon_tracking2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_balloon_tracking2.zip]}
      - {name: rgbd_bonn_crowd, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_crowd.zip]}
      - {name: rgbd_bonn_crowd2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_crowd2.zip]}
      - {name: rgbd_bonn_crowd3, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_crowd3.zip]}
      - {name: rgbd_bonn_kidnapping_box, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_kidnapping_box.zip]}
      - {name: rgbd_bonn_kidnapping_box2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_kidnapping_box2.zip]}
      - {name: rgbd_bonn_moving_nonobstructing_box, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_moving_nonobstructing_box.zip]}
      - {name: rgbd_bonn_moving_nonobstructing_box2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_moving_nonobstructing_box2.zip]}
      - {name: rgbd_bonn_moving_obstructing_box, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_moving_obstructing_box.zip]}
      - {name: rgbd_bonn_moving_obstructing_box2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_moving_obstructing_box2.zip]}
      - {name: rgbd_bonn_person_tracking, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_person_tracking.zip]}
      - {name: rgbd_bonn_person_tracking2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_person_tracking2.zip]}
      - {name: rgbd_bonn_placing_nonobstructing_box, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_placing_nonobstructing_box.zip]}
      - {name: rgbd_bonn_placing_nonobstructing_box2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_placing_nonobstructing_box2.zip]}
      - {name: rgbd_bonn_placing_nonobstructing_box3, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_placing_nonobstructing_box3.zip]}
      - {name: rgbd_bonn_placing_obstructing_box, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_placing_obstructing_box.zip]}
      - {name: rgbd_bonn_removing_nonobstructing_box, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_removing_nonobstructing_box.zip]}
      - {name: rgbd_bonn_removing_nonobstructing_box2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_removing_nonobstructing_box2.zip]}
      - {name: rgbd_bonn_removing_obstructing_box, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_removing_obstructing_box.zip]}
      - {name: rgbd_bonn_synchronous, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_synchronous.zip]}
      - {name: rgbd_bonn_synchronous2, camera: bonn, tags: [dynamic], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_synchronous2.zip]}
      - {name: rgbd_bonn_static, camera: bonn, tags: [static], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_static.zip]}
      - {name: rgbd_bonn_static_close_far, camera: bonn, tags: [static], urls: [https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_static_close_far.zip]}
  seven_scenes:
    kind: seven_scenes
    aliases: [7scenes, 7-scenes]
    description: Microsoft 7-Scenes (Shotton et al., CVPR 2013), Kinect v1 640x480, KinectFusion camera-to-world poses per frame, no timestamps (30 Hz assumed)
    licence: Microsoft Research non-commercial licence
    homepage: https://www.microsoft.com/en-us/research/project/rgb-d-dataset-7-scenes/
    cameras:
      # The intrinsics the dataset page gives for every scene (principal point at the centre).
      kinect: {width: 640, height: 480, fx: 585, fy: 585, cx: 320, cy: 240, fps: 30, depth_factor: 1000}
    # One zip per scene; inside, <scene>/seq-XX.zip (zip in zip), TrainSplit.txt, TestSplit.txt.
    archives:
      chess: {urls: [http://download.microsoft.com/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/chess.zip]}
      fire: {urls: [http://download.microsoft.com/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/fire.zip]}
      heads: {urls: [http://download.microsoft.com/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/heads.zip]}
      office: {urls: [http://download.microsoft.com/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/office.zip]}
      pumpkin: {urls: [http://download.microsoft.com/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/pumpkin.zip]}
      redkitchen: {urls: [http://download.microsoft.com/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/redkitchen.zip]}
      stairs: {urls: [http://download.microsoft.com/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/stairs.zip]}
    sequences:
      - {name: chess_seq-01, camera: kinect, tags: [chess], from: [{archive: chess, members: [chess/seq-01.zip]}]}
      - {name: chess_seq-02, camera: kinect, tags: [chess], from: [{archive: chess, members: [chess/seq-02.zip]}]}
      - {name: chess_seq-03, camera: kinect, tags: [chess], from: [{archive: chess, members: [chess/seq-03.zip]}]}
      - {name: chess_seq-04, camera: kinect, tags: [chess], from: [{archive: chess, members: [chess/seq-04.zip]}]}
      - {name: chess_seq-05, camera: kinect, tags: [chess], from: [{archive: chess, members: [chess/seq-05.zip]}]}
      - {name: chess_seq-06, camera: kinect, tags: [chess], from: [{archive: chess, members: [chess/seq-06.zip]}]}
      - {name: fire_seq-01, camera: kinect, tags: [fire], from: [{archive: fire, members: [fire/seq-01.zip]}]}
      - {name: fire_seq-02, camera: kinect, tags: [fire], from: [{archive: fire, members: [fire/seq-02.zip]}]}
      - {name: fire_seq-03, camera: kinect, tags: [fire], from: [{archive: fire, members: [fire/seq-03.zip]}]}
      - {name: fire_seq-04, camera: kinect, tags: [fire], from: [{archive: fire, members: [fire/seq-04.zip]}]}
      - {name: heads_seq-01, camera: kinect, tags: [heads], from: [{archive: heads, members: [heads/seq-01.zip]}]}
      - {name: heads_seq-02, camera: kinect, tags: [heads], from: [{archive: heads, members: [heads/seq-02.zip]}]}
      - {name: office_seq-01, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-01.zip]}]}
      - {name: office_seq-02, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-02.zip]}]}
      - {name: office_seq-03, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-03.zip]}]}
      - {name: office_seq-04, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-04.zip]}]}
      - {name: office_seq-05, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-05.zip]}]}
      - {name: office_seq-06, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-06.zip]}]}
      - {name: office_seq-07, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-07.zip]}]}
      - {name: office_seq-08, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-08.zip]}]}
      - {name: office_seq-09, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-09.zip]}]}
      - {name: office_seq-10, camera: kinect, tags: [office], from: [{archive: office, members: [office/seq-10.zip]}]}
      - {name: pumpkin_seq-01, camera: kinect, tags: [pumpkin], from: [{archive: pumpkin, members: [pumpkin/seq-01.zip]}]}
      - {name: pumpkin_seq-02, camera: kinect, tags: [pumpkin], from: [{archive: pumpkin, members: [pumpkin/seq-02.zip]}]}
      - {name: pumpkin_seq-03, camera: kinect, tags: [pumpkin], from: [{archive: pumpkin, members: [pumpkin/seq-03.zip]}]}
      - {name: pumpkin_seq-06, camera: kinect, tags: [pumpkin], from: [{archive: pumpkin, members: [pumpkin/seq-06.zip]}]}
      - {name: pumpkin_seq-07, camera: kinect, tags: [pumpkin], from: [{archive: pumpkin, members: [pumpkin/seq-07.zip]}]}
      - {name: pumpkin_seq-08, camera: kinect, tags: [pumpkin], from: [{archive: pumpkin, members: [pumpkin/seq-08.zip]}]}
      - {name: redkitchen_seq-01, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-01.zip]}]}
      - {name: redkitchen_seq-02, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-02.zip]}]}
      - {name: redkitchen_seq-03, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-03.zip]}]}
      - {name: redkitchen_seq-04, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-04.zip]}]}
      - {name: redkitchen_seq-05, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-05.zip]}]}
      - {name: redkitchen_seq-06, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-06.zip]}]}
      - {name: redkitchen_seq-07, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-07.zip]}]}
      - {name: redkitchen_seq-08, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-08.zip]}]}
      - {name: redkitchen_seq-11, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-11.zip]}]}
      - {name: redkitchen_seq-12, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-12.zip]}]}
      - {name: redkitchen_seq-13, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-13.zip]}]}
      - {name: redkitchen_seq-14, camera: kinect, tags: [redkitchen], from: [{archive: redkitchen, members: [redkitchen/seq-14.zip]}]}
      - {name: stairs_seq-01, camera: kinect, tags: [stairs], from: [{archive: stairs, members: [stairs/seq-01.zip]}]}
      - {name: stairs_seq-02, camera: kinect, tags: [stairs], from: [{archive: stairs, members: [stairs/seq-02.zip]}]}
      - {name: stairs_seq-03, camera: kinect, tags: [stairs], from: [{archive: stairs, members: [stairs/seq-03.zip]}]}
      - {name: stairs_seq-04, camera: kinect, tags: [stairs], from: [{archive: stairs, members: [stairs/seq-04.zip]}]}
      - {name: stairs_seq-05, camera: kinect, tags: [stairs], from: [{archive: stairs, members: [stairs/seq-05.zip]}]}
      - {name: stairs_seq-06, camera: kinect, tags: [stairs], from: [{archive: stairs, members: [stairs/seq-06.zip]}]}
  replica:
    kind: replica
    description: Replica (Straub et al. 2019) as rendered and distributed by NICE-SLAM (Zhu et al., CVPR 2022), 1200x680 RGB-D, 2000 frames per scene, no timestamps (30 Hz assumed)
    licence: Replica research terms (non-commercial)
    homepage: https://github.com/cvg/nice-slam
    cameras:
      # cam_params.json of the distribution (the adapter reads it when present; these are the same).
      nice_slam: {width: 1200, height: 680, fx: 600.0, fy: 600.0, cx: 599.5, cy: 339.5, fps: 30, depth_factor: 6553.5}
    # One zip for all eight scenes: Replica/<scene>/{results/, traj.txt}, Replica/cam_params.json.
    archives:
      replica: {urls: [https://cvg-data.inf.ethz.ch/nice-slam/data/Replica.zip]}
    sequences:
      - {name: office0, camera: nice_slam, tags: [office], from: [{archive: replica, members: [Replica/office0/, Replica/cam_params.json]}]}
      - {name: office1, camera: nice_slam, tags: [office], from: [{archive: replica, members: [Replica/office1/, Replica/cam_params.json]}]}
      - {name: office2, camera: nice_slam, tags: [office], from: [{archive: replica, members: [Replica/office2/, Replica/cam_params.json]}]}
      - {name: office3, camera: nice_slam, tags: [office], from: [{archive: replica, members: [Replica/office3/, Replica/cam_params.json]}]}
      - {name: office4, camera: nice_slam, tags: [office], from: [{archive: replica, members: [Replica/office4/, Replica/cam_params.json]}]}
      - {name: room0, camera: nice_slam, tags: [room], from: [{archive: replica, members: [Replica/room0/, Replica/cam_params.json]}]}
      - {name: room1, camera: nice_slam, tags: [room], from: [{archive: replica, members: [Replica/room1/, Replica/cam_params.json]}]}
      - {name: room2, camera: nice_slam, tags: [room], from: [{archive: replica, members: [Replica/room2/, Replica/cam_params.json]}]}
  tartanair:
    kind: tartanair
    description: TartanAir v1 training split (Wang et al., IROS 2020), AirSim renderings 640x480, 18 environments x Easy/Hard, 369 trajectories; poses in NED, no timestamps (10 Hz assumed)
    licence: CC BY 4.0
    homepage: https://theairlab.org/tartanair-dataset/
    cameras:
      tartanair: {width: 640, height: 480, fx: 320.0, fy: 320.0, cx: 320.0, cy: 240.0, fps: 10}
    # Per environment and difficulty one image_left.zip and one depth_left.zip holding every
    # trajectory: <env>/<Easy|Hard>/<Pnnn>/{image_left/, depth_left/, pose_left.txt}. First mirror:
    # the AirLab share of tartanair_tools' download list; second: the original Azure container.
    archives:
      abandonedfactory_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/abandonedfactory/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/abandonedfactory/Easy/image_left.zip], file_name: abandonedfactory_Easy_image_left.zip}
      abandonedfactory_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/abandonedfactory/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/abandonedfactory/Easy/depth_left.zip], file_name: abandonedfactory_Easy_depth_left.zip}
      abandonedfactory_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/abandonedfactory/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/abandonedfactory/Hard/image_left.zip], file_name: abandonedfactory_Hard_image_left.zip}
      abandonedfactory_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/abandonedfactory/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/abandonedfactory/Hard/depth_left.zip], file_name: abandonedfactory_Hard_depth_left.zip}
      abandonedfactory_night_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/abandonedfactory_night/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/abandonedfactory_night/Easy/image_left.zip], file_name: abandonedfactory_night_Easy_image_left.zip}
      abandonedfactory_night_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/abandonedfactory_night/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/abandonedfactory_night/Easy/depth_left.zip], file_name: abandonedfactory_night_Easy_depth_left.zip}
      abandonedfactory_night_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/abandonedfactory_night/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/abandonedfactory_night/Hard/image_left.zip], file_name: abandonedfactory_night_Hard_image_left.zip}
      abandonedfactory_night_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/abandonedfactory_night/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/abandonedfactory_night/Hard/depth_left.zip], file_name: abandonedfactory_night_Hard_depth_left.zip}
      amusement_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/amusement/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/amusement/Easy/image_left.zip], file_name: amusement_Easy_image_left.zip}
      amusement_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/amusement/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/amusement/Easy/depth_left.zip], file_name: amusement_Easy_depth_left.zip}
      amusement_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/amusement/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/amusement/Hard/image_left.zip], file_name: amusement_Hard_image_left.zip}
      amusement_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/amusement/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/amusement/Hard/depth_left.zip], file_name: amusement_Hard_depth_left.zip}
      carwelding_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/carwelding/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/carwelding/Easy/image_left.zip], file_name: carwelding_Easy_image_left.zip}
      carwelding_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/carwelding/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/carwelding/Easy/depth_left.zip], file_name: carwelding_Easy_depth_left.zip}
      carwelding_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/carwelding/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/carwelding/Hard/image_left.zip], file_name: carwelding_Hard_image_left.zip}
      carwelding_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/carwelding/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/carwelding/Hard/depth_left.zip], file_name: carwelding_Hard_depth_left.zip}
      endofworld_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/endofworld/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/endofworld/Easy/image_left.zip], file_name: endofworld_Easy_image_left.zip}
      endofworld_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/endofworld/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/endofworld/Easy/depth_left.zip], file_name: endofworld_Easy_depth_left.zip}
      endofworld_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/endofworld/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/endofworld/Hard/image_left.zip], file_name: endofworld_Hard_image_left.zip}
      endofworld_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/endofworld/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/endofworld/Hard/depth_left.zip], file_name: endofworld_Hard_depth_left.zip}
      gascola_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/gascola/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/gascola/Easy/image_left.zip], file_name: gascola_Easy_image_left.zip}
      gascola_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/gascola/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/gascola/Easy/depth_left.zip], file_name: gascola_Easy_depth_left.zip}
      gascola_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/gascola/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/gascola/Hard/image_left.zip], file_name: gascola_Hard_image_left.zip}
      gascola_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/gascola/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/gascola/Hard/depth_left.zip], file_name: gascola_Hard_depth_left.zip}
      hospital_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/hospital/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/hospital/Easy/image_left.zip], file_name: hospital_Easy_image_left.zip}
      hospital_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/hospital/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/hospital/Easy/depth_left.zip], file_name: hospital_Easy_depth_left.zip}
      hospital_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/hospital/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/hospital/Hard/image_left.zip], file_name: hospital_Hard_image_left.zip}
      hospital_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/hospital/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/hospital/Hard/depth_left.zip], file_name: hospital_Hard_depth_left.zip}
      japanesealley_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/japanesealley/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/japanesealley/Easy/image_left.zip], file_name: japanesealley_Easy_image_left.zip}
      japanesealley_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/japanesealley/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/japanesealley/Easy/depth_left.zip], file_name: japanesealley_Easy_depth_left.zip}
      japanesealley_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/japanesealley/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/japanesealley/Hard/image_left.zip], file_name: japanesealley_Hard_image_left.zip}
      japanesealley_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/japanesealley/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/japanesealley/Hard/depth_left.zip], file_name: japanesealley_Hard_depth_left.zip}
      neighborhood_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/neighborhood/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/neighborhood/Easy/image_left.zip], file_name: neighborhood_Easy_image_left.zip}
      neighborhood_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/neighborhood/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/neighborhood/Easy/depth_left.zip], file_name: neighborhood_Easy_depth_left.zip}
      neighborhood_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/neighborhood/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/neighborhood/Hard/image_left.zip], file_name: neighborhood_Hard_image_left.zip}
      neighborhood_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/neighborhood/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/neighborhood/Hard/depth_left.zip], file_name: neighborhood_Hard_depth_left.zip}
      ocean_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/ocean/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/ocean/Easy/image_left.zip], file_name: ocean_Easy_image_left.zip}
      ocean_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/ocean/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/ocean/Easy/depth_left.zip], file_name: ocean_Easy_depth_left.zip}
      ocean_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/ocean/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/ocean/Hard/image_left.zip], file_name: ocean_Hard_image_left.zip}
      ocean_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/ocean/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/ocean/Hard/depth_left.zip], file_name: ocean_Hard_depth_left.zip}
      office_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/office/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/office/Easy/image_left.zip], file_name: office_Easy_image_left.zip}
      office_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/office/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/office/Easy/depth_left.zip], file_name: office_Easy_depth_left.zip}
      office_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/office/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/office/Hard/image_left.zip], file_name: office_Hard_image_left.zip}
      office_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/office/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/office/Hard/depth_left.zip], file_name: office_Hard_depth_left.zip}
      office2_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/office2/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/office2/Easy/image_left.zip], file_name: office2_Easy_image_left.zip}
      office2_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/office2/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/office2/Easy/depth_left.zip], file_name: office2_Easy_depth_left.zip}
      office2_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/office2/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/office2/Hard/image_left.zip], file_name: office2_Hard_image_left.zip}
      office2_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/office2/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/office2/Hard/depth_left.zip], file_name: office2_Hard_depth_left.zip}
      oldtown_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/oldtown/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/oldtown/Easy/image_left.zip], file_name: oldtown_Easy_image_left.zip}
      oldtown_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/oldtown/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/oldtown/Easy/depth_left.zip], file_name: oldtown_Easy_depth_left.zip}
      oldtown_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/oldtown/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/oldtown/Hard/image_left.zip], file_name: oldtown_Hard_image_left.zip}
      oldtown_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/oldtown/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/oldtown/Hard/depth_left.zip], file_name: oldtown_Hard_depth_left.zip}
      seasidetown_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasidetown/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasidetown/Easy/image_left.zip], file_name: seasidetown_Easy_image_left.zip}
      seasidetown_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasidetown/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasidetown/Easy/depth_left.zip], file_name: seasidetown_Easy_depth_left.zip}
      seasidetown_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasidetown/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasidetown/Hard/image_left.zip], file_name: seasidetown_Hard_image_left.zip}
      seasidetown_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasidetown/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasidetown/Hard/depth_left.zip], file_name: seasidetown_Hard_depth_left.zip}
      seasonsforest_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasonsforest/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasonsforest/Easy/image_left.zip], file_name: seasonsforest_Easy_image_left.zip}
      seasonsforest_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasonsforest/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasonsforest/Easy/depth_left.zip], file_name: seasonsforest_Easy_depth_left.zip}
      seasonsforest_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasonsforest/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasonsforest/Hard/image_left.zip], file_name: seasonsforest_Hard_image_left.zip}
      seasonsforest_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasonsforest/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasonsforest/Hard/depth_left.zip], file_name: seasonsforest_Hard_depth_left.zip}
      seasonsforest_winter_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasonsforest_winter/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasonsforest_winter/Easy/image_left.zip], file_name: seasonsforest_winter_Easy_image_left.zip}
      seasonsforest_winter_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasonsforest_winter/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasonsforest_winter/Easy/depth_left.zip], file_name: seasonsforest_winter_Easy_depth_left.zip}
      seasonsforest_winter_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasonsforest_winter/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasonsforest_winter/Hard/image_left.zip], file_name: seasonsforest_winter_Hard_image_left.zip}
      seasonsforest_winter_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/seasonsforest_winter/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/seasonsforest_winter/Hard/depth_left.zip], file_name: seasonsforest_winter_Hard_depth_left.zip}
      soulcity_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/soulcity/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/soulcity/Easy/image_left.zip], file_name: soulcity_Easy_image_left.zip}
      soulcity_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/soulcity/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/soulcity/Easy/depth_left.zip], file_name: soulcity_Easy_depth_left.zip}
      soulcity_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/soulcity/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/soulcity/Hard/image_left.zip], file_name: soulcity_Hard_image_left.zip}
      soulcity_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/soulcity/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/soulcity/Hard/depth_left.zip], file_name: soulcity_Hard_depth_left.zip}
      westerndesert_Easy_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/westerndesert/Easy/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/westerndesert/Easy/image_left.zip], file_name: westerndesert_Easy_image_left.zip}
      westerndesert_Easy_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/westerndesert/Easy/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/westerndesert/Easy/depth_left.zip], file_name: westerndesert_Easy_depth_left.zip}
      westerndesert_Hard_image_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/westerndesert/Hard/image_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/westerndesert/Hard/image_left.zip], file_name: westerndesert_Hard_image_left.zip}
      westerndesert_Hard_depth_left: {urls: [https://airlab-share.andrew.cmu.edu:8081/tartanair/westerndesert/Hard/depth_left.zip, https://tartanair.blob.core.windows.net/tartanair-release1/westerndesert/Hard/depth_left.zip], file_name: westerndesert_Hard_depth_left.zip}
    sequences:
      - {name: abandonedfactory_Easy_P000, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P000/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P000/]}]}
      - {name: abandonedfactory_Easy_P001, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P001/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P001/]}]}
      - {name: abandonedfactory_Easy_P002, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P002/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P002/]}]}
      - {name: abandonedfactory_Easy_P004, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P004/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P004/]}]}
      - {name: abandonedfactory_Easy_P005, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P005/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P005/]}]}
      - {name: abandonedfactory_Easy_P006, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P006/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P006/]}]}
      - {name: abandonedfactory_Easy_P008, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P008/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P008/]}]}
      - {name: abandonedfactory_Easy_P009, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P009/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P009/]}]}
      - {name: abandonedfactory_Easy_P010, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P010/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P010/]}]}
      - {name: abandonedfactory_Easy_P011, camera: tartanair, tags: [abandonedfactory, easy], from: [{archive: abandonedfactory_Easy_image_left, members: [abandonedfactory/Easy/P011/]}, {archive: abandonedfactory_Easy_depth_left, members: [abandonedfactory/Easy/P011/]}]}
      - {name: abandonedfactory_Hard_P000, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P000/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P000/]}]}
      - {name: abandonedfactory_Hard_P001, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P001/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P001/]}]}
      - {name: abandonedfactory_Hard_P002, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P002/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P002/]}]}
      - {name: abandonedfactory_Hard_P003, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P003/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P003/]}]}
      - {name: abandonedfactory_Hard_P004, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P004/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P004/]}]}
      - {name: abandonedfactory_Hard_P005, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P005/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P005/]}]}
      - {name: abandonedfactory_Hard_P006, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P006/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P006/]}]}
      - {name: abandonedfactory_Hard_P007, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P007/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P007/]}]}
      - {name: abandonedfactory_Hard_P008, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P008/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P008/]}]}
      - {name: abandonedfactory_Hard_P009, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P009/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P009/]}]}
      - {name: abandonedfactory_Hard_P010, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P010/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P010/]}]}
      - {name: abandonedfactory_Hard_P011, camera: tartanair, tags: [abandonedfactory, hard], from: [{archive: abandonedfactory_Hard_image_left, members: [abandonedfactory/Hard/P011/]}, {archive: abandonedfactory_Hard_depth_left, members: [abandonedfactory/Hard/P011/]}]}
      - {name: abandonedfactory_night_Easy_P001, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P001/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P001/]}]}
      - {name: abandonedfactory_night_Easy_P002, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P002/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P002/]}]}
      - {name: abandonedfactory_night_Easy_P003, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P003/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P003/]}]}
      - {name: abandonedfactory_night_Easy_P004, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P004/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P004/]}]}
      - {name: abandonedfactory_night_Easy_P005, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P005/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P005/]}]}
      - {name: abandonedfactory_night_Easy_P006, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P006/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P006/]}]}
      - {name: abandonedfactory_night_Easy_P007, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P007/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P007/]}]}
      - {name: abandonedfactory_night_Easy_P008, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P008/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P008/]}]}
      - {name: abandonedfactory_night_Easy_P009, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P009/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P009/]}]}
      - {name: abandonedfactory_night_Easy_P010, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P010/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P010/]}]}
      - {name: abandonedfactory_night_Easy_P011, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P011/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P011/]}]}
      - {name: abandonedfactory_night_Easy_P012, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P012/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P012/]}]}
      - {name: abandonedfactory_night_Easy_P013, camera: tartanair, tags: [abandonedfactory_night, easy], from: [{archive: abandonedfactory_night_Easy_image_left, members: [abandonedfactory_night/Easy/P013/]}, {archive: abandonedfactory_night_Easy_depth_left, members: [abandonedfactory_night/Easy/P013/]}]}
      - {name: abandonedfactory_night_Hard_P000, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P000/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P000/]}]}
      - {name: abandonedfactory_night_Hard_P001, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P001/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P001/]}]}
      - {name: abandonedfactory_night_Hard_P002, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P002/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P002/]}]}
      - {name: abandonedfactory_night_Hard_P003, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P003/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P003/]}]}
      - {name: abandonedfactory_night_Hard_P005, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P005/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P005/]}]}
      - {name: abandonedfactory_night_Hard_P006, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P006/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P006/]}]}
      - {name: abandonedfactory_night_Hard_P007, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P007/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P007/]}]}
      - {name: abandonedfactory_night_Hard_P008, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P008/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P008/]}]}
      - {name: abandonedfactory_night_Hard_P009, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P009/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P009/]}]}
      - {name: abandonedfactory_night_Hard_P010, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P010/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P010/]}]}
      - {name: abandonedfactory_night_Hard_P011, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P011/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P011/]}]}
      - {name: abandonedfactory_night_Hard_P012, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P012/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P012/]}]}
      - {name: abandonedfactory_night_Hard_P013, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P013/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P013/]}]}
      - {name: abandonedfactory_night_Hard_P014, camera: tartanair, tags: [abandonedfactory_night, hard], from: [{archive: abandonedfactory_night_Hard_image_left, members: [abandonedfactory_night/Hard/P014/]}, {archive: abandonedfactory_night_Hard_depth_left, members: [abandonedfactory_night/Hard/P014/]}]}
      - {name: amusement_Easy_P001, camera: tartanair, tags: [amusement, easy], from: [{archive: amusement_Easy_image_left, members: [amusement/Easy/P001/]}, {archive: amusement_Easy_depth_left, members: [amusement/Easy/P001/]}]}
      - {name: amusement_Easy_P002, camera: tartanair, tags: [amusement, easy], from: [{archive: amusement_Easy_image_left, members: [amusement/Easy/P002/]}, {archive: amusement_Easy_depth_left, members: [amusement/Easy/P002/]}]}
      - {name: amusement_Easy_P003, camera: tartanair, tags: [amusement, easy], from: [{archive: amusement_Easy_image_left, members: [amusement/Easy/P003/]}, {archive: amusement_Easy_depth_left, members: [amusement/Easy/P003/]}]}
      - {name: amusement_Easy_P004, camera: tartanair, tags: [amusement, easy], from: [{archive: amusement_Easy_image_left, members: [amusement/Easy/P004/]}, {archive: amusement_Easy_depth_left, members: [amusement/Easy/P004/]}]}
      - {name: amusement_Easy_P006, camera: tartanair, tags: [amusement, easy], from: [{archive: amusement_Easy_image_left, members: [amusement/Easy/P006/]}, {archive: amusement_Easy_depth_left, members: [amusement/Easy/P006/]}]}
      - {name: amusement_Easy_P007, camera: tartanair, tags: [amusement, easy], from: [{archive: amusement_Easy_image_left, members: [amusement/Easy/P007/]}, {archive: amusement_Easy_depth_left, members: [amusement/Easy/P007/]}]}
      - {name: amusement_Easy_P008, camera: tartanair, tags: [amusement, easy], from: [{archive: amusement_Easy_image_left, members: [amusement/Easy/P008/]}, {archive: amusement_Easy_depth_left, members: [amusement/Easy/P008/]}]}
      - {name: amusement_Hard_P000, camera: tartanair, tags: [amusement, hard], from: [{archive: amusement_Hard_image_left, members: [amusement/Hard/P000/]}, {archive: amusement_Hard_depth_left, members: [amusement/Hard/P000/]}]}
      - {name: amusement_Hard_P001, camera: tartanair, tags: [amusement, hard], from: [{archive: amusement_Hard_image_left, members: [amusement/Hard/P001/]}, {archive: amusement_Hard_depth_left, members: [amusement/Hard/P001/]}]}
      - {name: amusement_Hard_P002, camera: tartanair, tags: [amusement, hard], from: [{archive: amusement_Hard_image_left, members: [amusement/Hard/P002/]}, {archive: amusement_Hard_depth_left, members: [amusement/Hard/P002/]}]}
      - {name: amusement_Hard_P003, camera: tartanair, tags: [amusement, hard], from: [{archive: amusement_Hard_image_left, members: [amusement/Hard/P003/]}, {archive: amusement_Hard_depth_left, members: [amusement/Hard/P003/]}]}
      - {name: amusement_Hard_P004, camera: tartanair, tags: [amusement, hard], from: [{archive: amusement_Hard_image_left, members: [amusement/Hard/P004/]}, {archive: amusement_Hard_depth_left, members: [amusement/Hard/P004/]}]}
      - {name: amusement_Hard_P005, camera: tartanair, tags: [amusement, hard], from: [{archive: amusement_Hard_image_left, members: [amusement/Hard/P005/]}, {archive: amusement_Hard_depth_left, members: [amusement/Hard/P005/]}]}
      - {name: amusement_Hard_P006, camera: tartanair, tags: [amusement, hard], from: [{archive: amusement_Hard_image_left, members: [amusement/Hard/P006/]}, {archive: amusement_Hard_depth_left, members: [amusement/Hard/P006/]}]}
      - {name: amusement_Hard_P007, camera: tartanair, tags: [amusement, hard], from: [{archive: amusement_Hard_image_left, members: [amusement/Hard/P007/]}, {archive: amusement_Hard_depth_left, members: [amusement/Hard/P007/]}]}
      - {name: carwelding_Easy_P001, camera: tartanair, tags: [carwelding, easy], from: [{archive: carwelding_Easy_image_left, members: [carwelding/Easy/P001/]}, {archive: carwelding_Easy_depth_left, members: [carwelding/Easy/P001/]}]}
      - {name: carwelding_Easy_P002, camera: tartanair, tags: [carwelding, easy], from: [{archive: carwelding_Easy_image_left, members: [carwelding/Easy/P002/]}, {archive: carwelding_Easy_depth_left, members: [carwelding/Easy/P002/]}]}
      - {name: carwelding_Easy_P004, camera: tartanair, tags: [carwelding, easy], from: [{archive: carwelding_Easy_image_left, members: [carwelding/Easy/P004/]}, {archive: carwelding_Easy_depth_left, members: [carwelding/Easy/P004/]}]}
      - {name: carwelding_Easy_P005, camera: tartanair, tags: [carwelding, easy], from: [{archive: carwelding_Easy_image_left, members: [carwelding/Easy/P005/]}, {archive: carwelding_Easy_depth_left, members: [carwelding/Easy/P005/]}]}
      - {name: carwelding_Easy_P006, camera: tartanair, tags: [carwelding, easy], from: [{archive: carwelding_Easy_image_left, members: [carwelding/Easy/P006/]}, {archive: carwelding_Easy_depth_left, members: [carwelding/Easy/P006/]}]}
      - {name: carwelding_Easy_P007, camera: tartanair, tags: [carwelding, easy], from: [{archive: carwelding_Easy_image_left, members: [carwelding/Easy/P007/]}, {archive: carwelding_Easy_depth_left, members: [carwelding/Easy/P007/]}]}
      - {name: carwelding_Hard_P000, camera: tartanair, tags: [carwelding, hard], from: [{archive: carwelding_Hard_image_left, members: [carwelding/Hard/P000/]}, {archive: carwelding_Hard_depth_left, members: [carwelding/Hard/P000/]}]}
      - {name: carwelding_Hard_P001, camera: tartanair, tags: [carwelding, hard], from: [{archive: carwelding_Hard_image_left, members: [carwelding/Hard/P001/]}, {archive: carwelding_Hard_depth_left, members: [carwelding/Hard/P001/]}]}
      - {name: carwelding_Hard_P002, camera: tartanair, tags: [carwelding, hard], from: [{archive: carwelding_Hard_image_left, members: [carwelding/Hard/P002/]}, {archive: carwelding_Hard_depth_left, members: [carwelding/Hard/P002/]}]}
      - {name: carwelding_Hard_P003, camera: tartanair, tags: [carwelding, hard], from: [{archive: carwelding_Hard_image_left, members: [carwelding/Hard/P003/]}, {archive: carwelding_Hard_depth_left, members: [carwelding/Hard/P003/]}]}
      - {name: endofworld_Easy_P000, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P000/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P000/]}]}
      - {name: endofworld_Easy_P001, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P001/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P001/]}]}
      - {name: endofworld_Easy_P002, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P002/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P002/]}]}
      - {name: endofworld_Easy_P003, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P003/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P003/]}]}
      - {name: endofworld_Easy_P004, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P004/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P004/]}]}
      - {name: endofworld_Easy_P005, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P005/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P005/]}]}
      - {name: endofworld_Easy_P006, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P006/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P006/]}]}
      - {name: endofworld_Easy_P007, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P007/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P007/]}]}
      - {name: endofworld_Easy_P008, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P008/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P008/]}]}
      - {name: endofworld_Easy_P009, camera: tartanair, tags: [endofworld, easy], from: [{archive: endofworld_Easy_image_left, members: [endofworld/Easy/P009/]}, {archive: endofworld_Easy_depth_left, members: [endofworld/Easy/P009/]}]}
      - {name: endofworld_Hard_P000, camera: tartanair, tags: [endofworld, hard], from: [{archive: endofworld_Hard_image_left, members: [endofworld/Hard/P000/]}, {archive: endofworld_Hard_depth_left, members: [endofworld/Hard/P000/]}]}
      - {name: endofworld_Hard_P001, camera: tartanair, tags: [endofworld, hard], from: [{archive: endofworld_Hard_image_left, members: [endofworld/Hard/P001/]}, {archive: endofworld_Hard_depth_left, members: [endofworld/Hard/P001/]}]}
      - {name: endofworld_Hard_P002, camera: tartanair, tags: [endofworld, hard], from: [{archive: endofworld_Hard_image_left, members: [endofworld/Hard/P002/]}, {archive: endofworld_Hard_depth_left, members: [endofworld/Hard/P002/]}]}
      - {name: endofworld_Hard_P005, camera: tartanair, tags: [endofworld, hard], from: [{archive: endofworld_Hard_image_left, members: [endofworld/Hard/P005/]}, {archive: endofworld_Hard_depth_left, members: [endofworld/Hard/P005/]}]}
      - {name: endofworld_Hard_P006, camera: tartanair, tags: [endofworld, hard], from: [{archive: endofworld_Hard_image_left, members: [endofworld/Hard/P006/]}, {archive: endofworld_Hard_depth_left, members: [endofworld/Hard/P006/]}]}
      - {name: gascola_Easy_P001, camera: tartanair, tags: [gascola, easy], from: [{archive: gascola_Easy_image_left, members: [gascola/Easy/P001/]}, {archive: gascola_Easy_depth_left, members: [gascola/Easy/P001/]}]}
      - {name: gascola_Easy_P003, camera: tartanair, tags: [gascola, easy], from: [{archive: gascola_Easy_image_left, members: [gascola/Easy/P003/]}, {archive: gascola_Easy_depth_left, members: [gascola/Easy/P003/]}]}
      - {name: gascola_Easy_P004, camera: tartanair, tags: [gascola, easy], from: [{archive: gascola_Easy_image_left, members: [gascola/Easy/P004/]}, {archive: gascola_Easy_depth_left, members: [gascola/Easy/P004/]}]}
      - {name: gascola_Easy_P005, camera: tartanair, tags: [gascola, easy], from: [{archive: gascola_Easy_image_left, members: [gascola/Easy/P005/]}, {archive: gascola_Easy_depth_left, members: [gascola/Easy/P005/]}]}
      - {name: gascola_Easy_P006, camera: tartanair, tags: [gascola, easy], from: [{archive: gascola_Easy_image_left, members: [gascola/Easy/P006/]}, {archive: gascola_Easy_depth_left, members: [gascola/Easy/P006/]}]}
      - {name: gascola_Easy_P007, camera: tartanair, tags: [gascola, easy], from: [{archive: gascola_Easy_image_left, members: [gascola/Easy/P007/]}, {archive: gascola_Easy_depth_left, members: [gascola/Easy/P007/]}]}
      - {name: gascola_Easy_P008, camera: tartanair, tags: [gascola, easy], from: [{archive: gascola_Easy_image_left, members: [gascola/Easy/P008/]}, {archive: gascola_Easy_depth_left, members: [gascola/Easy/P008/]}]}
      - {name: gascola_Hard_P000, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P000/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P000/]}]}
      - {name: gascola_Hard_P001, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P001/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P001/]}]}
      - {name: gascola_Hard_P002, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P002/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P002/]}]}
      - {name: gascola_Hard_P003, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P003/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P003/]}]}
      - {name: gascola_Hard_P004, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P004/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P004/]}]}
      - {name: gascola_Hard_P005, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P005/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P005/]}]}
      - {name: gascola_Hard_P006, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P006/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P006/]}]}
      - {name: gascola_Hard_P007, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P007/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P007/]}]}
      - {name: gascola_Hard_P008, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P008/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P008/]}]}
      - {name: gascola_Hard_P009, camera: tartanair, tags: [gascola, hard], from: [{archive: gascola_Hard_image_left, members: [gascola/Hard/P009/]}, {archive: gascola_Hard_depth_left, members: [gascola/Hard/P009/]}]}
      - {name: hospital_Easy_P000, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P000/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P000/]}]}
      - {name: hospital_Easy_P001, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P001/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P001/]}]}
      - {name: hospital_Easy_P002, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P002/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P002/]}]}
      - {name: hospital_Easy_P003, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P003/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P003/]}]}
      - {name: hospital_Easy_P004, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P004/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P004/]}]}
      - {name: hospital_Easy_P005, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P005/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P005/]}]}
      - {name: hospital_Easy_P006, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P006/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P006/]}]}
      - {name: hospital_Easy_P007, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P007/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P007/]}]}
      - {name: hospital_Easy_P008, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P008/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P008/]}]}
      - {name: hospital_Easy_P009, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P009/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P009/]}]}
      - {name: hospital_Easy_P010, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P010/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P010/]}]}
      - {name: hospital_Easy_P011, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P011/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P011/]}]}
      - {name: hospital_Easy_P012, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P012/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P012/]}]}
      - {name: hospital_Easy_P013, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P013/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P013/]}]}
      - {name: hospital_Easy_P014, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P014/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P014/]}]}
      - {name: hospital_Easy_P015, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P015/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P015/]}]}
      - {name: hospital_Easy_P016, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P016/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P016/]}]}
      - {name: hospital_Easy_P017, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P017/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P017/]}]}
      - {name: hospital_Easy_P018, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P018/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P018/]}]}
      - {name: hospital_Easy_P019, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P019/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P019/]}]}
      - {name: hospital_Easy_P020, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P020/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P020/]}]}
      - {name: hospital_Easy_P021, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P021/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P021/]}]}
      - {name: hospital_Easy_P022, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P022/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P022/]}]}
      - {name: hospital_Easy_P023, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P023/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P023/]}]}
      - {name: hospital_Easy_P024, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P024/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P024/]}]}
      - {name: hospital_Easy_P025, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P025/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P025/]}]}
      - {name: hospital_Easy_P026, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P026/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P026/]}]}
      - {name: hospital_Easy_P027, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P027/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P027/]}]}
      - {name: hospital_Easy_P028, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P028/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P028/]}]}
      - {name: hospital_Easy_P029, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P029/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P029/]}]}
      - {name: hospital_Easy_P030, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P030/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P030/]}]}
      - {name: hospital_Easy_P031, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P031/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P031/]}]}
      - {name: hospital_Easy_P032, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P032/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P032/]}]}
      - {name: hospital_Easy_P033, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P033/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P033/]}]}
      - {name: hospital_Easy_P034, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P034/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P034/]}]}
      - {name: hospital_Easy_P035, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P035/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P035/]}]}
      - {name: hospital_Easy_P036, camera: tartanair, tags: [hospital, easy], from: [{archive: hospital_Easy_image_left, members: [hospital/Easy/P036/]}, {archive: hospital_Easy_depth_left, members: [hospital/Easy/P036/]}]}
      - {name: hospital_Hard_P037, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P037/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P037/]}]}
      - {name: hospital_Hard_P038, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P038/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P038/]}]}
      - {name: hospital_Hard_P039, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P039/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P039/]}]}
      - {name: hospital_Hard_P040, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P040/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P040/]}]}
      - {name: hospital_Hard_P041, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P041/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P041/]}]}
      - {name: hospital_Hard_P042, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P042/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P042/]}]}
      - {name: hospital_Hard_P043, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P043/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P043/]}]}
      - {name: hospital_Hard_P044, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P044/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P044/]}]}
      - {name: hospital_Hard_P045, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P045/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P045/]}]}
      - {name: hospital_Hard_P046, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P046/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P046/]}]}
      - {name: hospital_Hard_P047, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P047/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P047/]}]}
      - {name: hospital_Hard_P048, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P048/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P048/]}]}
      - {name: hospital_Hard_P049, camera: tartanair, tags: [hospital, hard], from: [{archive: hospital_Hard_image_left, members: [hospital/Hard/P049/]}, {archive: hospital_Hard_depth_left, members: [hospital/Hard/P049/]}]}
      - {name: japanesealley_Easy_P001, camera: tartanair, tags: [japanesealley, easy], from: [{archive: japanesealley_Easy_image_left, members: [japanesealley/Easy/P001/]}, {archive: japanesealley_Easy_depth_left, members: [japanesealley/Easy/P001/]}]}
      - {name: japanesealley_Easy_P002, camera: tartanair, tags: [japanesealley, easy], from: [{archive: japanesealley_Easy_image_left, members: [japanesealley/Easy/P002/]}, {archive: japanesealley_Easy_depth_left, members: [japanesealley/Easy/P002/]}]}
      - {name: japanesealley_Easy_P003, camera: tartanair, tags: [japanesealley, easy], from: [{archive: japanesealley_Easy_image_left, members: [japanesealley/Easy/P003/]}, {archive: japanesealley_Easy_depth_left, members: [japanesealley/Easy/P003/]}]}
      - {name: japanesealley_Easy_P004, camera: tartanair, tags: [japanesealley, easy], from: [{archive: japanesealley_Easy_image_left, members: [japanesealley/Easy/P004/]}, {archive: japanesealley_Easy_depth_left, members: [japanesealley/Easy/P004/]}]}
      - {name: japanesealley_Easy_P005, camera: tartanair, tags: [japanesealley, easy], from: [{archive: japanesealley_Easy_image_left, members: [japanesealley/Easy/P005/]}, {archive: japanesealley_Easy_depth_left, members: [japanesealley/Easy/P005/]}]}
      - {name: japanesealley_Easy_P007, camera: tartanair, tags: [japanesealley, easy], from: [{archive: japanesealley_Easy_image_left, members: [japanesealley/Easy/P007/]}, {archive: japanesealley_Easy_depth_left, members: [japanesealley/Easy/P007/]}]}
      - {name: japanesealley_Hard_P000, camera: tartanair, tags: [japanesealley, hard], from: [{archive: japanesealley_Hard_image_left, members: [japanesealley/Hard/P000/]}, {archive: japanesealley_Hard_depth_left, members: [japanesealley/Hard/P000/]}]}
      - {name: japanesealley_Hard_P001, camera: tartanair, tags: [japanesealley, hard], from: [{archive: japanesealley_Hard_image_left, members: [japanesealley/Hard/P001/]}, {archive: japanesealley_Hard_depth_left, members: [japanesealley/Hard/P001/]}]}
      - {name: japanesealley_Hard_P002, camera: tartanair, tags: [japanesealley, hard], from: [{archive: japanesealley_Hard_image_left, members: [japanesealley/Hard/P002/]}, {archive: japanesealley_Hard_depth_left, members: [japanesealley/Hard/P002/]}]}
      - {name: japanesealley_Hard_P003, camera: tartanair, tags: [japanesealley, hard], from: [{archive: japanesealley_Hard_image_left, members: [japanesealley/Hard/P003/]}, {archive: japanesealley_Hard_depth_left, members: [japanesealley/Hard/P003/]}]}
      - {name: japanesealley_Hard_P004, camera: tartanair, tags: [japanesealley, hard], from: [{archive: japanesealley_Hard_image_left, members: [japanesealley/Hard/P004/]}, {archive: japanesealley_Hard_depth_left, members: [japanesealley/Hard/P004/]}]}
      - {name: japanesealley_Hard_P005, camera: tartanair, tags: [japanesealley, hard], from: [{archive: japanesealley_Hard_image_left, members: [japanesealley/Hard/P005/]}, {archive: japanesealley_Hard_depth_left, members: [japanesealley/Hard/P005/]}]}
      - {name: neighborhood_Easy_P000, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P000/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P000/]}]}
      - {name: neighborhood_Easy_P001, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P001/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P001/]}]}
      - {name: neighborhood_Easy_P002, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P002/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P002/]}]}
      - {name: neighborhood_Easy_P003, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P003/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P003/]}]}
      - {name: neighborhood_Easy_P004, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P004/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P004/]}]}
      - {name: neighborhood_Easy_P005, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P005/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P005/]}]}
      - {name: neighborhood_Easy_P007, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P007/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P007/]}]}
      - {name: neighborhood_Easy_P008, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P008/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P008/]}]}
      - {name: neighborhood_Easy_P009, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P009/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P009/]}]}
      - {name: neighborhood_Easy_P010, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P010/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P010/]}]}
      - {name: neighborhood_Easy_P012, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P012/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P012/]}]}
      - {name: neighborhood_Easy_P013, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P013/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P013/]}]}
      - {name: neighborhood_Easy_P014, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P014/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P014/]}]}
      - {name: neighborhood_Easy_P015, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P015/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P015/]}]}
      - {name: neighborhood_Easy_P016, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P016/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P016/]}]}
      - {name: neighborhood_Easy_P017, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P017/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P017/]}]}
      - {name: neighborhood_Easy_P018, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P018/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P018/]}]}
      - {name: neighborhood_Easy_P019, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P019/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P019/]}]}
      - {name: neighborhood_Easy_P020, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P020/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P020/]}]}
      - {name: neighborhood_Easy_P021, camera: tartanair, tags: [neighborhood, easy], from: [{archive: neighborhood_Easy_image_left, members: [neighborhood/Easy/P021/]}, {archive: neighborhood_Easy_depth_left, members: [neighborhood/Easy/P021/]}]}
      - {name: neighborhood_Hard_P000, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P000/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P000/]}]}
      - {name: neighborhood_Hard_P001, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P001/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P001/]}]}
      - {name: neighborhood_Hard_P002, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P002/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P002/]}]}
      - {name: neighborhood_Hard_P003, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P003/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P003/]}]}
      - {name: neighborhood_Hard_P004, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P004/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P004/]}]}
      - {name: neighborhood_Hard_P005, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P005/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P005/]}]}
      - {name: neighborhood_Hard_P006, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P006/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P006/]}]}
      - {name: neighborhood_Hard_P007, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P007/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P007/]}]}
      - {name: neighborhood_Hard_P008, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P008/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P008/]}]}
      - {name: neighborhood_Hard_P009, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P009/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P009/]}]}
      - {name: neighborhood_Hard_P010, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P010/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P010/]}]}
      - {name: neighborhood_Hard_P011, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P011/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P011/]}]}
      - {name: neighborhood_Hard_P012, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P012/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P012/]}]}
      - {name: neighborhood_Hard_P013, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P013/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P013/]}]}
      - {name: neighborhood_Hard_P014, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P014/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P014/]}]}
      - {name: neighborhood_Hard_P015, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P015/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P015/]}]}
      - {name: neighborhood_Hard_P016, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P016/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P016/]}]}
      - {name: neighborhood_Hard_P017, camera: tartanair, tags: [neighborhood, hard], from: [{archive: neighborhood_Hard_image_left, members: [neighborhood/Hard/P017/]}, {archive: neighborhood_Hard_depth_left, members: [neighborhood/Hard/P017/]}]}
      - {name: ocean_Easy_P000, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P000/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P000/]}]}
      - {name: ocean_Easy_P001, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P001/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P001/]}]}
      - {name: ocean_Easy_P002, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P002/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P002/]}]}
      - {name: ocean_Easy_P004, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P004/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P004/]}]}
      - {name: ocean_Easy_P005, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P005/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P005/]}]}
      - {name: ocean_Easy_P006, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P006/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P006/]}]}
      - {name: ocean_Easy_P008, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P008/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P008/]}]}
      - {name: ocean_Easy_P009, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P009/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P009/]}]}
      - {name: ocean_Easy_P010, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P010/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P010/]}]}
      - {name: ocean_Easy_P011, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P011/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P011/]}]}
      - {name: ocean_Easy_P012, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P012/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P012/]}]}
      - {name: ocean_Easy_P013, camera: tartanair, tags: [ocean, easy], from: [{archive: ocean_Easy_image_left, members: [ocean/Easy/P013/]}, {archive: ocean_Easy_depth_left, members: [ocean/Easy/P013/]}]}
      - {name: ocean_Hard_P000, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P000/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P000/]}]}
      - {name: ocean_Hard_P001, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P001/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P001/]}]}
      - {name: ocean_Hard_P002, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P002/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P002/]}]}
      - {name: ocean_Hard_P003, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P003/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P003/]}]}
      - {name: ocean_Hard_P004, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P004/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P004/]}]}
      - {name: ocean_Hard_P005, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P005/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P005/]}]}
      - {name: ocean_Hard_P006, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P006/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P006/]}]}
      - {name: ocean_Hard_P007, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P007/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P007/]}]}
      - {name: ocean_Hard_P008, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P008/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P008/]}]}
      - {name: ocean_Hard_P009, camera: tartanair, tags: [ocean, hard], from: [{archive: ocean_Hard_image_left, members: [ocean/Hard/P009/]}, {archive: ocean_Hard_depth_left, members: [ocean/Hard/P009/]}]}
      - {name: office_Easy_P000, camera: tartanair, tags: [office, easy], from: [{archive: office_Easy_image_left, members: [office/Easy/P000/]}, {archive: office_Easy_depth_left, members: [office/Easy/P000/]}]}
      - {name: office_Easy_P001, camera: tartanair, tags: [office, easy], from: [{archive: office_Easy_image_left, members: [office/Easy/P001/]}, {archive: office_Easy_depth_left, members: [office/Easy/P001/]}]}
      - {name: office_Easy_P002, camera: tartanair, tags: [office, easy], from: [{archive: office_Easy_image_left, members: [office/Easy/P002/]}, {archive: office_Easy_depth_left, members: [office/Easy/P002/]}]}
      - {name: office_Easy_P003, camera: tartanair, tags: [office, easy], from: [{archive: office_Easy_image_left, members: [office/Easy/P003/]}, {archive: office_Easy_depth_left, members: [office/Easy/P003/]}]}
      - {name: office_Easy_P004, camera: tartanair, tags: [office, easy], from: [{archive: office_Easy_image_left, members: [office/Easy/P004/]}, {archive: office_Easy_depth_left, members: [office/Easy/P004/]}]}
      - {name: office_Easy_P005, camera: tartanair, tags: [office, easy], from: [{archive: office_Easy_image_left, members: [office/Easy/P005/]}, {archive: office_Easy_depth_left, members: [office/Easy/P005/]}]}
      - {name: office_Easy_P006, camera: tartanair, tags: [office, easy], from: [{archive: office_Easy_image_left, members: [office/Easy/P006/]}, {archive: office_Easy_depth_left, members: [office/Easy/P006/]}]}
      - {name: office_Hard_P000, camera: tartanair, tags: [office, hard], from: [{archive: office_Hard_image_left, members: [office/Hard/P000/]}, {archive: office_Hard_depth_left, members: [office/Hard/P000/]}]}
      - {name: office_Hard_P001, camera: tartanair, tags: [office, hard], from: [{archive: office_Hard_image_left, members: [office/Hard/P001/]}, {archive: office_Hard_depth_left, members: [office/Hard/P001/]}]}
      - {name: office_Hard_P002, camera: tartanair, tags: [office, hard], from: [{archive: office_Hard_image_left, members: [office/Hard/P002/]}, {archive: office_Hard_depth_left, members: [office/Hard/P002/]}]}
      - {name: office_Hard_P003, camera: tartanair, tags: [office, hard], from: [{archive: office_Hard_image_left, members: [office/Hard/P003/]}, {archive: office_Hard_depth_left, members: [office/Hard/P003/]}]}
      - {name: office_Hard_P004, camera: tartanair, tags: [office, hard], from: [{archive: office_Hard_image_left, members: [office/Hard/P004/]}, {archive: office_Hard_depth_left, members: [office/Hard/P004/]}]}
      - {name: office_Hard_P005, camera: tartanair, tags: [office, hard], from: [{archive: office_Hard_image_left, members: [office/Hard/P005/]}, {archive: office_Hard_depth_left, members: [office/Hard/P005/]}]}
      - {name: office_Hard_P006, camera: tartanair, tags: [office, hard], from: [{archive: office_Hard_image_left, members: [office/Hard/P006/]}, {archive: office_Hard_depth_left, members: [office/Hard/P006/]}]}
      - {name: office_Hard_P007, camera: tartanair, tags: [office, hard], from: [{archive: office_Hard_image_left, members: [office/Hard/P007/]}, {archive: office_Hard_depth_left, members: [office/Hard/P007/]}]}
      - {name: office2_Easy_P000, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P000/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P000/]}]}
      - {name: office2_Easy_P003, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P003/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P003/]}]}
      - {name: office2_Easy_P004, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P004/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P004/]}]}
      - {name: office2_Easy_P005, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P005/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P005/]}]}
      - {name: office2_Easy_P006, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P006/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P006/]}]}
      - {name: office2_Easy_P007, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P007/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P007/]}]}
      - {name: office2_Easy_P008, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P008/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P008/]}]}
      - {name: office2_Easy_P009, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P009/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P009/]}]}
      - {name: office2_Easy_P010, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P010/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P010/]}]}
      - {name: office2_Easy_P011, camera: tartanair, tags: [office2, easy], from: [{archive: office2_Easy_image_left, members: [office2/Easy/P011/]}, {archive: office2_Easy_depth_left, members: [office2/Easy/P011/]}]}
      - {name: office2_Hard_P000, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P000/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P000/]}]}
      - {name: office2_Hard_P001, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P001/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P001/]}]}
      - {name: office2_Hard_P002, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P002/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P002/]}]}
      - {name: office2_Hard_P003, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P003/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P003/]}]}
      - {name: office2_Hard_P004, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P004/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P004/]}]}
      - {name: office2_Hard_P005, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P005/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P005/]}]}
      - {name: office2_Hard_P006, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P006/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P006/]}]}
      - {name: office2_Hard_P007, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P007/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P007/]}]}
      - {name: office2_Hard_P008, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P008/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P008/]}]}
      - {name: office2_Hard_P009, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P009/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P009/]}]}
      - {name: office2_Hard_P010, camera: tartanair, tags: [office2, hard], from: [{archive: office2_Hard_image_left, members: [office2/Hard/P010/]}, {archive: office2_Hard_depth_left, members: [office2/Hard/P010/]}]}
      - {name: oldtown_Easy_P000, camera: tartanair, tags: [oldtown, easy], from: [{archive: oldtown_Easy_image_left, members: [oldtown/Easy/P000/]}, {archive: oldtown_Easy_depth_left, members: [oldtown/Easy/P000/]}]}
      - {name: oldtown_Easy_P001, camera: tartanair, tags: [oldtown, easy], from: [{archive: oldtown_Easy_image_left, members: [oldtown/Easy/P001/]}, {archive: oldtown_Easy_depth_left, members: [oldtown/Easy/P001/]}]}
      - {name: oldtown_Easy_P002, camera: tartanair, tags: [oldtown, easy], from: [{archive: oldtown_Easy_image_left, members: [oldtown/Easy/P002/]}, {archive: oldtown_Easy_depth_left, members: [oldtown/Easy/P002/]}]}
      - {name: oldtown_Easy_P004, camera: tartanair, tags: [oldtown, easy], from: [{archive: oldtown_Easy_image_left, members: [oldtown/Easy/P004/]}, {archive: oldtown_Easy_depth_left, members: [oldtown/Easy/P004/]}]}
      - {name: oldtown_Easy_P005, camera: tartanair, tags: [oldtown, easy], from: [{archive: oldtown_Easy_image_left, members: [oldtown/Easy/P005/]}, {archive: oldtown_Easy_depth_left, members: [oldtown/Easy/P005/]}]}
      - {name: oldtown_Easy_P007, camera: tartanair, tags: [oldtown, easy], from: [{archive: oldtown_Easy_image_left, members: [oldtown/Easy/P007/]}, {archive: oldtown_Easy_depth_left, members: [oldtown/Easy/P007/]}]}
      - {name: oldtown_Hard_P000, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P000/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P000/]}]}
      - {name: oldtown_Hard_P001, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P001/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P001/]}]}
      - {name: oldtown_Hard_P002, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P002/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P002/]}]}
      - {name: oldtown_Hard_P003, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P003/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P003/]}]}
      - {name: oldtown_Hard_P004, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P004/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P004/]}]}
      - {name: oldtown_Hard_P005, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P005/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P005/]}]}
      - {name: oldtown_Hard_P006, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P006/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P006/]}]}
      - {name: oldtown_Hard_P007, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P007/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P007/]}]}
      - {name: oldtown_Hard_P008, camera: tartanair, tags: [oldtown, hard], from: [{archive: oldtown_Hard_image_left, members: [oldtown/Hard/P008/]}, {archive: oldtown_Hard_depth_left, members: [oldtown/Hard/P008/]}]}
      - {name: seasidetown_Easy_P000, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P000/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P000/]}]}
      - {name: seasidetown_Easy_P001, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P001/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P001/]}]}
      - {name: seasidetown_Easy_P002, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P002/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P002/]}]}
      - {name: seasidetown_Easy_P003, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P003/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P003/]}]}
      - {name: seasidetown_Easy_P004, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P004/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P004/]}]}
      - {name: seasidetown_Easy_P005, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P005/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P005/]}]}
      - {name: seasidetown_Easy_P006, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P006/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P006/]}]}
      - {name: seasidetown_Easy_P007, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P007/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P007/]}]}
      - {name: seasidetown_Easy_P008, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P008/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P008/]}]}
      - {name: seasidetown_Easy_P009, camera: tartanair, tags: [seasidetown, easy], from: [{archive: seasidetown_Easy_image_left, members: [seasidetown/Easy/P009/]}, {archive: seasidetown_Easy_depth_left, members: [seasidetown/Easy/P009/]}]}
      - {name: seasidetown_Hard_P000, camera: tartanair, tags: [seasidetown, hard], from: [{archive: seasidetown_Hard_image_left, members: [seasidetown/Hard/P000/]}, {archive: seasidetown_Hard_depth_left, members: [seasidetown/Hard/P000/]}]}
      - {name: seasidetown_Hard_P001, camera: tartanair, tags: [seasidetown, hard], from: [{archive: seasidetown_Hard_image_left, members: [seasidetown/Hard/P001/]}, {archive: seasidetown_Hard_depth_left, members: [seasidetown/Hard/P001/]}]}
      - {name: seasidetown_Hard_P002, camera: tartanair, tags: [seasidetown, hard], from: [{archive: seasidetown_Hard_image_left, members: [seasidetown/Hard/P002/]}, {archive: seasidetown_Hard_depth_left, members: [seasidetown/Hard/P002/]}]}
      - {name: seasidetown_Hard_P003, camera: tartanair, tags: [seasidetown, hard], from: [{archive: seasidetown_Hard_image_left, members: [seasidetown/Hard/P003/]}, {archive: seasidetown_Hard_depth_left, members: [seasidetown/Hard/P003/]}]}
      - {name: seasidetown_Hard_P004, camera: tartanair, tags: [seasidetown, hard], from: [{archive: seasidetown_Hard_image_left, members: [seasidetown/Hard/P004/]}, {archive: seasidetown_Hard_depth_left, members: [seasidetown/Hard/P004/]}]}
      - {name: seasonsforest_Easy_P001, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P001/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P001/]}]}
      - {name: seasonsforest_Easy_P002, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P002/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P002/]}]}
      - {name: seasonsforest_Easy_P003, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P003/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P003/]}]}
      - {name: seasonsforest_Easy_P004, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P004/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P004/]}]}
      - {name: seasonsforest_Easy_P005, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P005/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P005/]}]}
      - {name: seasonsforest_Easy_P007, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P007/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P007/]}]}
      - {name: seasonsforest_Easy_P008, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P008/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P008/]}]}
      - {name: seasonsforest_Easy_P009, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P009/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P009/]}]}
      - {name: seasonsforest_Easy_P010, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P010/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P010/]}]}
      - {name: seasonsforest_Easy_P011, camera: tartanair, tags: [seasonsforest, easy], from: [{archive: seasonsforest_Easy_image_left, members: [seasonsforest/Easy/P011/]}, {archive: seasonsforest_Easy_depth_left, members: [seasonsforest/Easy/P011/]}]}
      - {name: seasonsforest_Hard_P001, camera: tartanair, tags: [seasonsforest, hard], from: [{archive: seasonsforest_Hard_image_left, members: [seasonsforest/Hard/P001/]}, {archive: seasonsforest_Hard_depth_left, members: [seasonsforest/Hard/P001/]}]}
      - {name: seasonsforest_Hard_P002, camera: tartanair, tags: [seasonsforest, hard], from: [{archive: seasonsforest_Hard_image_left, members: [seasonsforest/Hard/P002/]}, {archive: seasonsforest_Hard_depth_left, members: [seasonsforest/Hard/P002/]}]}
      - {name: seasonsforest_Hard_P004, camera: tartanair, tags: [seasonsforest, hard], from: [{archive: seasonsforest_Hard_image_left, members: [seasonsforest/Hard/P004/]}, {archive: seasonsforest_Hard_depth_left, members: [seasonsforest/Hard/P004/]}]}
      - {name: seasonsforest_Hard_P005, camera: tartanair, tags: [seasonsforest, hard], from: [{archive: seasonsforest_Hard_image_left, members: [seasonsforest/Hard/P005/]}, {archive: seasonsforest_Hard_depth_left, members: [seasonsforest/Hard/P005/]}]}
      - {name: seasonsforest_Hard_P006, camera: tartanair, tags: [seasonsforest, hard], from: [{archive: seasonsforest_Hard_image_left, members: [seasonsforest/Hard/P006/]}, {archive: seasonsforest_Hard_depth_left, members: [seasonsforest/Hard/P006/]}]}
      - {name: seasonsforest_winter_Easy_P000, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P000/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P000/]}]}
      - {name: seasonsforest_winter_Easy_P001, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P001/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P001/]}]}
      - {name: seasonsforest_winter_Easy_P002, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P002/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P002/]}]}
      - {name: seasonsforest_winter_Easy_P003, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P003/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P003/]}]}
      - {name: seasonsforest_winter_Easy_P004, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P004/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P004/]}]}
      - {name: seasonsforest_winter_Easy_P005, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P005/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P005/]}]}
      - {name: seasonsforest_winter_Easy_P006, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P006/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P006/]}]}
      - {name: seasonsforest_winter_Easy_P007, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P007/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P007/]}]}
      - {name: seasonsforest_winter_Easy_P008, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P008/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P008/]}]}
      - {name: seasonsforest_winter_Easy_P009, camera: tartanair, tags: [seasonsforest_winter, easy], from: [{archive: seasonsforest_winter_Easy_image_left, members: [seasonsforest_winter/Easy/P009/]}, {archive: seasonsforest_winter_Easy_depth_left, members: [seasonsforest_winter/Easy/P009/]}]}
      - {name: seasonsforest_winter_Hard_P010, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P010/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P010/]}]}
      - {name: seasonsforest_winter_Hard_P011, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P011/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P011/]}]}
      - {name: seasonsforest_winter_Hard_P012, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P012/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P012/]}]}
      - {name: seasonsforest_winter_Hard_P013, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P013/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P013/]}]}
      - {name: seasonsforest_winter_Hard_P014, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P014/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P014/]}]}
      - {name: seasonsforest_winter_Hard_P015, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P015/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P015/]}]}
      - {name: seasonsforest_winter_Hard_P016, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P016/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P016/]}]}
      - {name: seasonsforest_winter_Hard_P017, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P017/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P017/]}]}
      - {name: seasonsforest_winter_Hard_P018, camera: tartanair, tags: [seasonsforest_winter, hard], from: [{archive: seasonsforest_winter_Hard_image_left, members: [seasonsforest_winter/Hard/P018/]}, {archive: seasonsforest_winter_Hard_depth_left, members: [seasonsforest_winter/Hard/P018/]}]}
      - {name: soulcity_Easy_P000, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P000/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P000/]}]}
      - {name: soulcity_Easy_P001, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P001/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P001/]}]}
      - {name: soulcity_Easy_P002, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P002/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P002/]}]}
      - {name: soulcity_Easy_P003, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P003/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P003/]}]}
      - {name: soulcity_Easy_P004, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P004/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P004/]}]}
      - {name: soulcity_Easy_P005, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P005/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P005/]}]}
      - {name: soulcity_Easy_P006, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P006/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P006/]}]}
      - {name: soulcity_Easy_P007, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P007/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P007/]}]}
      - {name: soulcity_Easy_P008, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P008/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P008/]}]}
      - {name: soulcity_Easy_P009, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P009/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P009/]}]}
      - {name: soulcity_Easy_P010, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P010/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P010/]}]}
      - {name: soulcity_Easy_P011, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P011/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P011/]}]}
      - {name: soulcity_Easy_P012, camera: tartanair, tags: [soulcity, easy], from: [{archive: soulcity_Easy_image_left, members: [soulcity/Easy/P012/]}, {archive: soulcity_Easy_depth_left, members: [soulcity/Easy/P012/]}]}
      - {name: soulcity_Hard_P000, camera: tartanair, tags: [soulcity, hard], from: [{archive: soulcity_Hard_image_left, members: [soulcity/Hard/P000/]}, {archive: soulcity_Hard_depth_left, members: [soulcity/Hard/P000/]}]}
      - {name: soulcity_Hard_P001, camera: tartanair, tags: [soulcity, hard], from: [{archive: soulcity_Hard_image_left, members: [soulcity/Hard/P001/]}, {archive: soulcity_Hard_depth_left, members: [soulcity/Hard/P001/]}]}
      - {name: soulcity_Hard_P002, camera: tartanair, tags: [soulcity, hard], from: [{archive: soulcity_Hard_image_left, members: [soulcity/Hard/P002/]}, {archive: soulcity_Hard_depth_left, members: [soulcity/Hard/P002/]}]}
      - {name: soulcity_Hard_P003, camera: tartanair, tags: [soulcity, hard], from: [{archive: soulcity_Hard_image_left, members: [soulcity/Hard/P003/]}, {archive: soulcity_Hard_depth_left, members: [soulcity/Hard/P003/]}]}
      - {name: soulcity_Hard_P004, camera: tartanair, tags: [soulcity, hard], from: [{archive: soulcity_Hard_image_left, members: [soulcity/Hard/P004/]}, {archive: soulcity_Hard_depth_left, members: [soulcity/Hard/P004/]}]}
      - {name: soulcity_Hard_P005, camera: tartanair, tags: [soulcity, hard], from: [{archive: soulcity_Hard_image_left, members: [soulcity/Hard/P005/]}, {archive: soulcity_Hard_depth_left, members: [soulcity/Hard/P005/]}]}
      - {name: soulcity_Hard_P008, camera: tartanair, tags: [soulcity, hard], from: [{archive: soulcity_Hard_image_left, members: [soulcity/Hard/P008/]}, {archive: soulcity_Hard_depth_left, members: [soulcity/Hard/P008/]}]}
      - {name: soulcity_Hard_P009, camera: tartanair, tags: [soulcity, hard], from: [{archive: soulcity_Hard_image_left, members: [soulcity/Hard/P009/]}, {archive: soulcity_Hard_depth_left, members: [soulcity/Hard/P009/]}]}
      - {name: westerndesert_Easy_P001, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P001/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P001/]}]}
      - {name: westerndesert_Easy_P002, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P002/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P002/]}]}
      - {name: westerndesert_Easy_P004, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P004/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P004/]}]}
      - {name: westerndesert_Easy_P005, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P005/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P005/]}]}
      - {name: westerndesert_Easy_P006, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P006/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P006/]}]}
      - {name: westerndesert_Easy_P007, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P007/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P007/]}]}
      - {name: westerndesert_Easy_P008, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P008/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P008/]}]}
      - {name: westerndesert_Easy_P009, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P009/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P009/]}]}
      - {name: westerndesert_Easy_P010, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P010/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P010/]}]}
      - {name: westerndesert_Easy_P011, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P011/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P011/]}]}
      - {name: westerndesert_Easy_P012, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P012/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P012/]}]}
      - {name: westerndesert_Easy_P013, camera: tartanair, tags: [westerndesert, easy], from: [{archive: westerndesert_Easy_image_left, members: [westerndesert/Easy/P013/]}, {archive: westerndesert_Easy_depth_left, members: [westerndesert/Easy/P013/]}]}
      - {name: westerndesert_Hard_P000, camera: tartanair, tags: [westerndesert, hard], from: [{archive: westerndesert_Hard_image_left, members: [westerndesert/Hard/P000/]}, {archive: westerndesert_Hard_depth_left, members: [westerndesert/Hard/P000/]}]}
      - {name: westerndesert_Hard_P001, camera: tartanair, tags: [westerndesert, hard], from: [{archive: westerndesert_Hard_image_left, members: [westerndesert/Hard/P001/]}, {archive: westerndesert_Hard_depth_left, members: [westerndesert/Hard/P001/]}]}
      - {name: westerndesert_Hard_P002, camera: tartanair, tags: [westerndesert, hard], from: [{archive: westerndesert_Hard_image_left, members: [westerndesert/Hard/P002/]}, {archive: westerndesert_Hard_depth_left, members: [westerndesert/Hard/P002/]}]}
      - {name: westerndesert_Hard_P003, camera: tartanair, tags: [westerndesert, hard], from: [{archive: westerndesert_Hard_image_left, members: [westerndesert/Hard/P003/]}, {archive: westerndesert_Hard_depth_left, members: [westerndesert/Hard/P003/]}]}
      - {name: westerndesert_Hard_P004, camera: tartanair, tags: [westerndesert, hard], from: [{archive: westerndesert_Hard_image_left, members: [westerndesert/Hard/P004/]}, {archive: westerndesert_Hard_depth_left, members: [westerndesert/Hard/P004/]}]}
      - {name: westerndesert_Hard_P005, camera: tartanair, tags: [westerndesert, hard], from: [{archive: westerndesert_Hard_image_left, members: [westerndesert/Hard/P005/]}, {archive: westerndesert_Hard_depth_left, members: [westerndesert/Hard/P005/]}]}
      - {name: westerndesert_Hard_P006, camera: tartanair, tags: [westerndesert, hard], from: [{archive: westerndesert_Hard_image_left, members: [westerndesert/Hard/P006/]}, {archive: westerndesert_Hard_depth_left, members: [westerndesert/Hard/P006/]}]}
      - {name: westerndesert_Hard_P007, camera: tartanair, tags: [westerndesert, hard], from: [{archive: westerndesert_Hard_image_left, members: [westerndesert/Hard/P007/]}, {archive: westerndesert_Hard_depth_left, members: [westerndesert/Hard/P007/]}]}
  # Built-in: rendered by `evalctl synth`'s renderer (orchestrator/src/adapt/synth/), nothing
  # downloaded. `params` are SynthConfig keys (seed, frames, fps, width, height, speed, noise,
  # motion_blur, blur_samples); the output is a pure function of them.
  synthetic:
    kind: synthetic
    description: Textured indoor room (planes + boxes) seen along a smooth hand-held path, RGB + 16-bit depth + exact ground truth
    licence: GPL-3.0-or-later (generated by evalctl)
    sequences:
      - name: room_s1_300f_30hz
        description: the demo sequence (evalctl demo), 10 s at 30 Hz, 640x480
        tags: [synthetic, demo]
        params: {seed: 1, frames: 300, fps: 30}
      - name: room_s2_600f_60hz
        tags: [synthetic, framerate]
        params: {seed: 2, frames: 600, fps: 60}
      - name: room_s3_300f_30hz_blur
        tags: [synthetic, blur]
        params: {seed: 3, frames: 300, fps: 30, motion_blur: 0.5, noise: 2.0}
