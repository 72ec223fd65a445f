# "rect3" of the MIT push dataset (Yu et al. 2016): a 13 mm stainless-steel plate. Size and mass
# from the dataset (docs/model.md#the-mit-push-dataset). The dataset's shapes/rect3_ext.npy outline is this turned
# by 90 deg (0.135 m along y). NOT checked against data (the shared copies hold no rect3 push):
# run `pushcli import mcube` on rect3 pushes before you trust the orientation.
# Friction values are representative (steel plate on plywood, steel probe), not the dataset's own.
name: mcube-rect3
shape: {type: rectangle, size: [0.13501, 0.08994]}   # m
height: 0.013                                        # m
mass: 1.2508                                         # kg
com_offset: [0.0, 0.0]                               # m
friction:
  table:  {static: 0.25, kinetic: 0.22}
  finger: {static: 0.27, kinetic: 0.25}
