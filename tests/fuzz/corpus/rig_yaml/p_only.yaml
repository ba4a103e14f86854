cameras:
  - name: cam0
    image_size_px: [640, 480]
    P: [[415.7, 0, 319.5, 100], [0, 415.7, 239.5, -50], [0, 0, 1, 3]]
  - name: cam1
    image_size_px: [640, 480]
    intrinsics: {fx_px: 415.7, fy_px: 415.7, cx_px: 319.5, cy_px: 239.5}
    X_WC:
      p_WC_m: [1.2, -1.8, 3.0]
      R_WC: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
