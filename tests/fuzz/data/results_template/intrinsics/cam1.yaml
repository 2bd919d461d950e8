%YAML:1.0
---
camera_name: cam1
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.7613888917821680e+02, 0., 3.1701190535010352e+02, 0.,
       7.7575942535035767e+02, 2.2857922815538592e+02, 0., 0., 1. ]
distortion_model: plumb_bob
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -8.3893277494337865e-02, 0., 0., 0., 0. ]
intrinsics_std: !!opencv-matrix
   rows: 1
   cols: 9
   dt: d
   data: [ 3.2770086676886230e+01, 3.1594568719808226e+01,
       8.4653765744753535e+00, 5.4867368926407870e+01,
       1.5181809982405578e-01, 0., 0., 0., 0. ]
avg_reprojection_error: 4.0464156258259731e-01
nframes: 30
