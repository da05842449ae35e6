"""Published numbers of Xie & Maciejewski (2018), as printed, for tests and the report.

Values are those of the paper (and of its reading notes where the text conversion garbled
them). Keep this module free of computation so that nothing here can depend on ftdesign's
own results.
"""

from __future__ import annotations

import numpy as np

#: Section III.B.1, Fig. 1: planar 3R link lengths for sigma = 1, by failure case.
FIG1_PROBABILITIES = {
    "equal": (1 / 3, 1 / 3, 1 / 3),
    "joint 1": (1.0, 0.0, 0.0),
    "joint 2": (0.0, 1.0, 0.0),
    "joint 3": (0.0, 0.0, 1.0),
}
FIG1_LINK_LENGTHS = {
    "equal": (np.sqrt(2), np.sqrt(2), np.sqrt(2 / 3)),
    "joint 1": (1.0, np.sqrt(2), 1.0),
    "joint 2": (1.0, 1.0, 1.0),
    "joint 3": (np.sqrt(2), 1.0, 0.0),
}

#: Section III.B.2, Fig. 2: spatial positioning 4R, equal probabilities: singular values
#: after any single failure.
FIG2_POST_FAILURE_SINGULAR_VALUES = (1.00, 1.00, 0.50)

#: Section III.C: weights behind eq. (24), rounded to two digits (footnote 1).
EQ24_WEIGHTS = np.array([0.15, 0.11, 0.11, 0.12, 0.19, 0.19, 0.12])

#: Section III.C, eq. (24): the 6 x 7 isotropic revolute Jacobian, rounded to two digits.
EQ24_JACOBIAN = np.array(
    [
        [-0.38, -1.02, 0.52, -0.39, -0.10, 0.48, 0.69],
        [0.04, -0.30, 0.39, 0.79, -0.70, 0.59, -0.79],
        [-0.91, -0.16, -0.84, 0.57, 0.52, 0.41, 0.01],
        [0.68, -0.28, -0.79, 0.44, -0.65, -0.03, 0.74],
        [-0.66, 0.51, 0.56, 0.66, -0.39, -0.55, 0.65],
        [-0.31, 0.81, -0.23, -0.61, -0.66, 0.83, 0.17],
    ]
)

#: Section III.C, eq. (21): singular value of the isotropic 6 x 7 revolute Jacobian.
SIGMA_7R = float(np.sqrt(7 / 3))

#: Section IV, Fig. 4: the optimal family lies on l3 = 0.4.
FIG4_OPTIMAL_L3 = 0.4

#: Section IV, Fig. 6: l = [0.3, 0.3, 0.4]; optimal configurations in degrees.
FIG6_LINK_LENGTHS = (0.30, 0.30, 0.40)
FIG6_CONFIG_EQUAL_AND_JOINT2_DEG = (59.0, 39.0, 115.0)
FIG6_CONFIG_JOINT1_AND_JOINT3_DEG = (55.0, 44.0, 111.0)

#: Section IV, Fig. 7: a robot whose optimal configurations differ widely.
FIG7_LINK_LENGTHS = (0.43, 0.29, 0.28)

#: Section IV, Fig. 5(b): boundary line l1 = 1 - (sqrt(2)/2 + 1) l2.
FIG5B_SLOPE = np.sqrt(2) / 2 + 1
