%YAML:1.0
---
camera_name: cam2
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 8.0272583809629089e+02, 0., 3.1370293417612118e+02, 0.,
       8.0228279725639618e+02, 2.5246758414032286e+02, 0., 0., 1. ]
distortion_model: plumb_bob
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -6.6484926601363195e-02, 0., 0., 0., 0. ]
intrinsics_std: !!opencv-matrix
   rows: 1
   cols: 9
   dt: d
   data: [ 8.7959606495838027e+00, 8.6643871894014364e+00,
       2.7684782448158094e+00, 1.1140744275461138e+01,
       3.5252800692334343e-02, 0., 0., 0., 0. ]
avg_reprojection_error: 4.1383897310062884e-01
nframes: 30
