%YAML:1.0
---
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.25e+02, 0., 3.2e+02, 0., 5.25e+02, 2.4e+02, 0., 0., 1. ]
