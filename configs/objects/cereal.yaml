# Cereal box (more than half empty), one of the paper's three objects. docs/model.md#reference-objects, Table I.
# Long and thin: the paper reports it got "stuck" and oscillated more than the others.
name: cereal
shape: {type: rectangle, size: [0.052, 0.192]}   # m
height: 0.26                                     # m
mass: 0.268                                      # kg, on a scale (the paper explored 0.241)
com_offset: [0.0, 0.0]                           # m
friction:
  table:  {static: 0.343, kinetic: 0.292}
  finger: {static: 0.938, kinetic: 0.660}
