# Coffee package (full), one of the paper's three objects. docs/model.md#reference-objects, Table I.
name: coffee
shape: {type: rectangle, size: [0.062, 0.093]}   # m
height: 0.18                                     # m
mass: 0.520                                      # kg, on a scale (the paper explored 0.510)
com_offset: [0.0, 0.0]                           # m
friction:
  table:  {static: 0.313, kinetic: 0.240}
  finger: {static: 0.885, kinetic: 0.733}
