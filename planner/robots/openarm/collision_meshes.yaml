# Where openarm_description's collision meshes sit in openarm.urdf's link frames: the <collision>
# origin and scale of enactic/openarm_description @ af6f035 (right arm, so the arm meshes are not
# mirrored). Read only by cosmik-fit-capsules (tools/fit_capsules), which fits `capsule` to every
# mesh that names it; the meshes themselves are not in this tree (files relative to --mesh-root,
# a checkout of openarm_description).
# The hand capsule holds the hand and both fingers, each finger both closed (finger joint 0) and
# fully open (0.044 m): whatever the gripper does, it stays inside.
meshes:
  - {capsule: link0, link: openarm_link0, file: meshes/arm/v10/collision/link0_symp.stl, xyz: [0.0, 0.0, 0.0], scale: [0.001, 0.001, 0.001]}
  - {capsule: link1, link: openarm_link1, file: meshes/arm/v10/collision/link1_symp.stl, xyz: [0.0, 0.0, -0.0625], scale: [0.001, 0.001, 0.001]}
  - {capsule: link2, link: openarm_link2, file: meshes/arm/v10/collision/link2_symp.stl, xyz: [0.0301, 0.0, -0.1225], scale: [0.001, 0.001, 0.001]}
  - {capsule: link3, link: openarm_link3, file: meshes/arm/v10/collision/link3_symp.stl, xyz: [0.0, 0.0, -0.18875], scale: [0.001, 0.001, 0.001]}
  - {capsule: link4, link: openarm_link4, file: meshes/arm/v10/collision/link4_symp.stl, xyz: [0.0, -0.0315, -0.3425], scale: [0.001, 0.001, 0.001]}
  - {capsule: link5, link: openarm_link5, file: meshes/arm/v10/collision/link5_symp.stl, xyz: [0.0, 0.0, -0.438], scale: [0.001, 0.001, 0.001]}
  - {capsule: link6, link: openarm_link6, file: meshes/arm/v10/collision/link6_symp.stl, xyz: [-0.0375, 0.0, -0.5585], scale: [0.001, 0.001, 0.001]}
  - {capsule: link7, link: openarm_link7, file: meshes/arm/v10/collision/link7_symp.stl, xyz: [0.0, 0.0, -0.5585], scale: [0.001, 0.001, 0.001]}
  - {capsule: hand, link: openarm_hand, file: meshes/ee/openarm_hand/collision/hand.stl, xyz: [0.0, 0.005, -0.6585], scale: [0.001, 0.001, 0.001]}
  # Fingers: hand frame + finger joint origin (left 0 0.012 0.015, right 0 0 0.015) + the
  # finger's mesh origin (left 0 -0.05 -0.673001, right 0 0.05 -0.673001, mirrored in y).
  - {capsule: hand, link: openarm_hand, file: meshes/ee/openarm_hand/collision/finger.stl, xyz: [0.0, -0.038, -0.658001], scale: [0.001, 0.001, 0.001]}
  - {capsule: hand, link: openarm_hand, file: meshes/ee/openarm_hand/collision/finger.stl, xyz: [0.0, 0.006, -0.658001], scale: [0.001, 0.001, 0.001]}
  - {capsule: hand, link: openarm_hand, file: meshes/ee/openarm_hand/collision/finger.stl, xyz: [0.0, 0.05, -0.658001], scale: [0.001, -0.001, 0.001]}
  - {capsule: hand, link: openarm_hand, file: meshes/ee/openarm_hand/collision/finger.stl, xyz: [0.0, 0.006, -0.658001], scale: [0.001, -0.001, 0.001]}
