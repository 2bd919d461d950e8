%YAML:1.0
---
camera_name: cam0
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.8342325222266493e+02, 0., 3.2617313142427162e+02, 0.,
       7.8469061844162627e+02, 2.3101207506031329e+02, 0., 0., 1. ]
distortion_model: plumb_bob
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -8.0230462397677380e-02, 0., 0., 0., 0. ]
intrinsics_std: !!opencv-matrix
   rows: 1
   cols: 9
   dt: d
   data: [ 1.1025049030948679e+01, 1.1034490614273986e+01,
       3.3765086875971666e+00, 1.3474204182478008e+01,
       4.6145782948718163e-02, 0., 0., 0., 0. ]
avg_reprojection_error: 4.1913930641554503e-01
nframes: 30
