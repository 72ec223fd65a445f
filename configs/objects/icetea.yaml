# Ice tea box (liquid inside), one of the paper's three objects.
# Footprint, height and scale weight from the authors' public code; friction from the paper's
# Table I (explored values; the only measurement published). docs/model.md#reference-objects.
name: icetea
shape: {type: rectangle, size: [0.090, 0.090]}   # m: l1 along x, l2 along y
height: 0.23                                     # m
mass: 0.400                                      # kg, on a scale (the paper explored 0.419)
com_offset: [0.0, 0.0]                           # m, centre of pressure vs centroid (sim truth)
friction:
  table:  {static: 0.298, kinetic: 0.269}        # object-table
  finger: {static: 0.693, kinetic: 0.567}        # finger-object
