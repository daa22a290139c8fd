# datasets.yaml — the dataset manifest of evalctl (schema: orchestrator/src/manifest/datasets.rs).
#
# datasets.<name>:            folder name under <data_root>
#   kind:                     adapter: tum | icl_nuim | euroc | kitti | local | synthetic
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
  # Built-in (issue 8): rendered by `evalctl synth`'s renderer (orchestrator/src/synth/), nothing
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
