# "rect1" of the MIT push dataset (Yu et al. 2016, "More than a Million Ways to Be Pushed"):
# a 13 mm stainless-steel plate. Size and mass from the dataset (docs/model.md#the-mit-push-dataset).
# The friction values are representative of a steel plate on plywood pushed by a steel probe,
# not the dataset's own measurements: set them to the surface you compare against.
name: mcube-rect1
shape: {type: rectangle, size: [0.090, 0.090]}   # m
height: 0.013                                    # m
mass: 0.8374                                     # kg
com_offset: [0.0, 0.0]                           # m
friction:
  table:  {static: 0.25, kinetic: 0.22}
  finger: {static: 0.27, kinetic: 0.25}
