"""Footprints the model tests run over: the paper's boxes, the MIT hexagon, irregular polygons."""

from __future__ import annotations

import numpy as np

from pushcli.model.shapes import Polygon, Rectangle

PAPER_BOXES = [
    Rectangle((0.09, 0.09)),  # ice tea, docs/model.md#reference-objects
    Rectangle((0.062, 0.093)),  # coffee, docs/model.md#reference-objects
    Rectangle((0.052, 0.192)),  # cereal, docs/model.md#reference-objects
]
# MIT push dataset hexagon, circumradius 0.0605 m, corners at k x 60 degrees (docs/model.md#the-mit-push-dataset)
MCUBE_HEX = Polygon(tuple((0.0605 * np.cos(k * np.pi / 3.0), 0.0605 * np.sin(k * np.pi / 3.0)) for k in range(6)))
IRREGULAR_PENTAGON = Polygon(((-0.03, -0.02), (0.05, -0.035), (0.07, 0.01), (0.02, 0.06), (-0.04, 0.03)))
TRIANGLE = Polygon(((-0.04, -0.03), (0.06, -0.01), (-0.01, 0.05)))
