# "ellip3" of the MIT push dataset (Yu et al. 2016): a 13 mm stainless-steel ellipse, semi-axes
# 52.414 mm (x) and 78.615 mm (y), as a 60-corner polygon on the outline. The dataset's
# shapes/ellip3_ext.npy outline has its long axis along x; the dataset's object frame has it
# along y (turned by 90 deg; by symmetry +90 and -90 are the same outline). Checked against the
# shared ABS pushes: the probe centre stays 3.9-6.4 mm from it while pushing (probe radius
# 4.75 mm); unturned, it would be 22 mm inside.
# Mass: not in our notes; 13 mm stainless steel (7900 kg/m^3) x area, an estimate.
# Friction values are representative (steel plate on plywood, steel probe), not the dataset's own.
name: mcube-ellip3
shape:
  type: polygon
  vertices:                                      # m, counter-clockwise about the centroid
    - [0.052414, 0.000000]
    - [0.052127, 0.008218]
    - [0.051269, 0.016345]
    - [0.049849, 0.024293]
    - [0.047883, 0.031976]
    - [0.045392, 0.039307]
    - [0.042404, 0.046209]
    - [0.038951, 0.052604]
    - [0.035072, 0.058422]
    - [0.030808, 0.063601]
    - [0.026207, 0.068083]
    - [0.021319, 0.071818]
    - [0.016197, 0.074767]
    - [0.010897, 0.076897]
    - [0.005479, 0.078184]
    - [0.000000, 0.078615]
    - [-0.005479, 0.078184]
    - [-0.010897, 0.076897]
    - [-0.016197, 0.074767]
    - [-0.021319, 0.071818]
    - [-0.026207, 0.068083]
    - [-0.030808, 0.063601]
    - [-0.035072, 0.058422]
    - [-0.038951, 0.052604]
    - [-0.042404, 0.046209]
    - [-0.045392, 0.039307]
    - [-0.047883, 0.031976]
    - [-0.049849, 0.024293]
    - [-0.051269, 0.016345]
    - [-0.052127, 0.008218]
    - [-0.052414, 0.000000]
    - [-0.052127, -0.008218]
    - [-0.051269, -0.016345]
    - [-0.049849, -0.024293]
    - [-0.047883, -0.031976]
    - [-0.045392, -0.039307]
    - [-0.042404, -0.046209]
    - [-0.038951, -0.052604]
    - [-0.035072, -0.058422]
    - [-0.030808, -0.063601]
    - [-0.026207, -0.068083]
    - [-0.021319, -0.071818]
    - [-0.016197, -0.074767]
    - [-0.010897, -0.076897]
    - [-0.005479, -0.078184]
    - [0.000000, -0.078615]
    - [0.005479, -0.078184]
    - [0.010897, -0.076897]
    - [0.016197, -0.074767]
    - [0.021319, -0.071818]
    - [0.026207, -0.068083]
    - [0.030808, -0.063601]
    - [0.035072, -0.058422]
    - [0.038951, -0.052604]
    - [0.042404, -0.046209]
    - [0.045392, -0.039307]
    - [0.047883, -0.031976]
    - [0.049849, -0.024293]
    - [0.051269, -0.016345]
    - [0.052127, -0.008218]
height: 0.013                                    # m
mass: 1.3270                                     # kg: 7900 kg/m^3 x the area below x 0.013 m (not weighed)
com_offset: [0.0, 0.0]                           # m
friction:
  table:  {static: 0.25, kinetic: 0.22}
  finger: {static: 0.27, kinetic: 0.25}
