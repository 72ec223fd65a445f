# "hex" of the MIT push dataset (Yu et al. 2016): a 13 mm stainless-steel regular hexagon,
# circumradius 0.0605 m, corners at k x 60 degrees, 0.9827 kg (docs/model.md#the-mit-push-dataset).
# Friction values are representative (steel on plywood, steel probe), not the dataset's own.
name: mcube-hex
shape:
  type: polygon
  vertices:                                      # m, counter-clockwise about the centroid
    - [0.060500, 0.000000]
    - [0.030250, 0.052395]
    - [-0.030250, 0.052395]
    - [-0.060500, 0.000000]
    - [-0.030250, -0.052395]
    - [0.030250, -0.052395]
height: 0.013                                    # m
mass: 0.9827                                     # kg
com_offset: [0.0, 0.0]                           # m
friction:
  table:  {static: 0.25, kinetic: 0.22}
  finger: {static: 0.27, kinetic: 0.25}
