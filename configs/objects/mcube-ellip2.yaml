# "ellip2" of the MIT push dataset (Yu et al. 2016): a 13 mm stainless-steel ellipse, semi-axes
# 52.4 mm (x) and 65.508 mm (y), as a 60-corner polygon on the outline. The semi-axes are those of
# the dataset's shapes/ellip2_ext.npy outline, turned by 90 deg as the ellip3 outline has to be to
# fit its pushes (and rect2/rect3's to match the dataset's stated sizes). NOT checked against data
# (the shared copies hold no ellip2 push): run `pushcli import mcube` on ellip2 pushes before you
# trust the orientation; a wrong one makes the outline check refuse them.
# Mass: not in our notes; 13 mm stainless steel (7900 kg/m^3) x area, an estimate.
# Friction values are representative (steel plate on plywood, steel probe), not the dataset's own.
name: mcube-ellip2
shape:
  type: polygon
  vertices:                                      # m, counter-clockwise about the centroid
    - [0.052400, 0.000000]
    - [0.052113, 0.006847]
    - [0.051255, 0.013620]
    - [0.049835, 0.020243]
    - [0.047870, 0.026645]
    - [0.045380, 0.032754]
    - [0.042392, 0.038505]
    - [0.038941, 0.043833]
    - [0.035062, 0.048682]
    - [0.030800, 0.052997]
    - [0.026200, 0.056732]
    - [0.021313, 0.059845]
    - [0.016192, 0.062302]
    - [0.010895, 0.064076]
    - [0.005477, 0.065149]
    - [0.000000, 0.065508]
    - [-0.005477, 0.065149]
    - [-0.010895, 0.064076]
    - [-0.016192, 0.062302]
    - [-0.021313, 0.059845]
    - [-0.026200, 0.056732]
    - [-0.030800, 0.052997]
    - [-0.035062, 0.048682]
    - [-0.038941, 0.043833]
    - [-0.042392, 0.038505]
    - [-0.045380, 0.032754]
    - [-0.047870, 0.026645]
    - [-0.049835, 0.020243]
    - [-0.051255, 0.013620]
    - [-0.052113, 0.006847]
    - [-0.052400, 0.000000]
    - [-0.052113, -0.006847]
    - [-0.051255, -0.013620]
    - [-0.049835, -0.020243]
    - [-0.047870, -0.026645]
    - [-0.045380, -0.032754]
    - [-0.042392, -0.038505]
    - [-0.038941, -0.043833]
    - [-0.035062, -0.048682]
    - [-0.030800, -0.052997]
    - [-0.026200, -0.056732]
    - [-0.021313, -0.059845]
    - [-0.016192, -0.062302]
    - [-0.010895, -0.064076]
    - [-0.005477, -0.065149]
    - [0.000000, -0.065508]
    - [0.005477, -0.065149]
    - [0.010895, -0.064076]
    - [0.016192, -0.062302]
    - [0.021313, -0.059845]
    - [0.026200, -0.056732]
    - [0.030800, -0.052997]
    - [0.035062, -0.048682]
    - [0.038941, -0.043833]
    - [0.042392, -0.038505]
    - [0.045380, -0.032754]
    - [0.047870, -0.026645]
    - [0.049835, -0.020243]
    - [0.051255, -0.013620]
    - [0.052113, -0.006847]
height: 0.013                                    # m
mass: 1.1055                                     # kg: 7900 kg/m^3 x the area below x 0.013 m (not weighed)
com_offset: [0.0, 0.0]                           # m
friction:
  table:  {static: 0.25, kinetic: 0.22}
  finger: {static: 0.27, kinetic: 0.25}
