"""Named numerical tolerances used across ftdesign.

Every tolerance has a name here so that tests, checks and documentation refer to the same
number. Values are absolute unless the name says otherwise (``RTOL_``: relative). The
modules that use a tolerance import it from here; some re-export it under the same name
(for example :data:`ftdesign.spatial7r.ATOL_EXACT_7R`).

Examples
--------
>>> from ftdesign.tolerances import ATOL_REALIZATION, RTOL_GRAM_REFINE
>>> ATOL_REALIZATION, RTOL_GRAM_REFINE
(1e-09, 1e-06)
"""

from __future__ import annotations

# --- Inputs (ftdesign.checks) ------------------------------------------------------------

#: A spatial Jacobian column is revolute when ``| ||omega|| - 1 |`` and ``|v . omega|`` are
#: at most this (the realization itself is verified to ``ATOL_REALIZATION``).
ATOL_REVOLUTE = 1e-9

#: The rotation block ``R`` of a homogeneous transform must satisfy ``R R^T = I`` to this.
ATOL_ROTATION = 1e-9

#: The last row of a homogeneous transform must be ``[0, 0, 0, 1]`` to this.
ATOL_HOMOGENEOUS_ROW = 1e-12

# --- Measures, null spaces, isotropic Jacobians (Sections II and III.A) ------------------

#: Isotropy ``J J^T = sigma^2 I`` is accepted to this absolute error.
ATOL_ISOTROPY = 1e-10

#: Row norms of a null-space basis, and the orthonormality of that basis.
ATOL_NULL_SPACE = 1e-10

#: A post-failure ``sigma_min^2`` from the eigenvalues of the Gram matrix
#: ``J J^T - sum_S j_i j_i^T`` that lies below this times the largest eigenvalue of
#: ``J J^T`` is recomputed by an SVD of the reduced Jacobian (the Gram route loses the
#: relative accuracy of tiny singular values).
RTOL_GRAM_REFINE = 1e-6

#: The same threshold for the numpy route (:mod:`ftdesign.measures`), which keeps plain
#: eigenvalues of the Gram matrix rather than Rayleigh quotients: such a value carries about
#: ``eps lambda_max / lambda`` relative error, so values below this fraction go to the SVD
#: and the route stays within 1e-10 relative of a per-matrix SVD (about 2e-11 at the
#: threshold).
RTOL_GRAM_REFINE_NUMPY = 1e-5

#: Relative rank tolerance: a singular value below ``RTOL_RANK * sigma_max`` counts as zero.
RTOL_RANK = 1e-12

#: Prescribed null-space row norms may exceed one by this before they are refused
#: (:func:`ftdesign.isotropic.isotropic_frame`), and their squares may miss ``n - m`` by
#: ``ATOL_ROW_NORMS_SUM``.
ATOL_ROW_NORMS = 1e-12

#: See :data:`ATOL_ROW_NORMS`.
ATOL_ROW_NORMS_SUM = 1e-9

#: Squared row norm left over by the water filling of eq. (29) below which nothing is
#: shared among the zero-weight joints.
ATOL_WATER_FILLING = 1e-12

# --- Realization of Jacobians as robots (Section III.B) ----------------------------------

#: A realized robot's Jacobian must equal its target Jacobian to this absolute error.
ATOL_REALIZATION = 1e-9

#: pinocchio's and MuJoCo's readings of one MJCF model (end-effector pose and Jacobian) must
#: agree to this, relative to the chain's size (:func:`ftdesign.interop.load_mjcf`).
ATOL_MJCF_AGREEMENT = 1e-9

#: Two axes whose unit directions have a cross product shorter than this are treated as
#: parallel. The angle ignored then moves the Jacobian by about this times the robot's size,
#: far below ``ATOL_REALIZATION``; the verification checks it in any case.
ATOL_PARALLEL = 1e-10

#: Two lines (or a line and a point) closer than this, in metres, meet.
ATOL_INTERSECT = 1e-12

#: Below this length a column of ``v`` counts as zero (the axis meets the end effector).
ATOL_ZERO_COLUMN = 1e-12

#: Two planar designs are the same when link lengths, relative joint angles and weights
#: agree to this many decimals.
DECIMALS_DISTINCT = 9

# --- Spatial 7R designs (Section III.C) --------------------------------------------------

#: A design is exact when every condition (isotropy, revolute columns, null-space row
#: norms) holds to this absolute error.
ATOL_EXACT_7R = 1e-10

#: Stopping tolerances handed to Levenberg-Marquardt (relative changes in x, cost, gradient).
LM_TOL = 1e-15

#: A nearest-weights search that ends this close to the target is retried as an exact
#: solve at the target from its angles (the target was realizable after all).
ATOL_DISTANCE_REACHED = 1e-6

#: Two starts reach "the same" nearest point when their distances differ by less than this
#: (the penalty continuation fixes a distance to about 1e-6).
ATOL_SAME_DISTANCE = 1e-5

#: Relative singular-value cut-off of the minimum-norm Gauss-Newton step (the residual has
#: three identically dependent rows and, on the boundary of the realizable set, a
#: singular angle Jacobian).
RCOND_PROJECTION = 1e-12

#: Distance kept from the norm bound ``nu_i^2 <= 1 - 3/n`` when a start must be moved
#: inside it.
NORM_BOUND_MARGIN = 1e-3

#: Smallest ``||v_i||^2`` used inside the nearest-weights search (keeps ``d||v|| / dw``
#: finite).
FLOOR_V_SQUARED = 1e-12

# --- Several simultaneous failures (Section III.D.2) -------------------------------------

#: Squared singular values are floored here before the square root's derivative is taken.
FLOOR_SIGMA_SQUARED = 1e-24

#: Curvature pairs with ``<s, y>`` at or below this times ``||s|| ||y||`` are not stored
#: by the Riemannian BFGS of :mod:`ftdesign.multifailure.stiefel`.
RTOL_CURVATURE = 1e-12

# --- The Section IV sweep ----------------------------------------------------------------

#: Samples whose value is within ``TIE_RTOL * (2 pi / samples)^2`` (relative) of a
#: component's maximum are ties: the sampled manifold cannot tell them apart (a smooth
#: maximum sampled at spacing ``h`` is missed by about ``h^2 / 2`` relative). Exact ties
#: arise too, where a component does not depend on the elbow branch or is flat along a
#: family of configurations (joint 2 failing: any configuration with link 3 perpendicular to
#: the end-effector vector). Ties are broken toward the configuration of the first case, so
#: the robot moves as little as possible when the case changes (as in the paper's Fig. 6).
#: The reported component value is always the sampled maximum itself.
TIE_RTOL = 0.5

#: ... but never more than this (relative), so that coarse sampling does not tie values
#: that differ visibly.
TIE_RTOL_MAX = 1e-3

#: The configuration recovered for a component must reproduce its maximum to this
#: absolute error (the same arithmetic is used twice; the margin covers nothing else).
VALUE_ATOL = 1e-12

#: Samples whose sub-chain vector ``V`` is shorter than this (times the total length) are
#: dropped: they reach only the single radius ``r = l_a`` (a set of measure zero).
RHO_MIN = 1e-12

#: A sampled joint angle (radians) counts as inside its joint limits up to this, so that a
#: limit the manifold grid hits exactly keeps its sample.
ATOL_JOINT_LIMIT = 1e-12

#: A failure's cross coefficient ``e2`` below this times the scale of ``e1`` and ``e3``
#: counts as zero: its ``sigma_min`` does not depend on the elbow branch.
RTOL_BRANCHLESS = 1e-14

#: The reachability bands of the sweep kernel are widened by this times ``l_a + rho_max``
#: (generous: which points a sample reaches is decided by ``g^2 >= 0`` in any case).
RTOL_REACH_PAD = 1e-9

#: A grid step must divide the total link length to this relative error.
RTOL_GRID_STEP = 1e-9

# --- Existing robots (ftdesign.analysis, ftdesign.interop) -------------------------------

#: Position error (m) and orientation error (rad) accepted as "at the pose".
ATOL_POSE = 1e-9

#: A URDF joint limit beyond this magnitude is treated as no limit.
URDF_NO_LIMIT = 1e10

# --- Reproduction of the paper's results (the report's rows and the tests of the same) ---
# One name per threshold: ftdesign.report.sections and the tests that check the same
# published result import it from here.

#: Closed forms and exact constructions (isotropic Jacobians, link lengths, zero columns)
#: compared with the paper's values: double precision.
ATOL_EXACT_CONSTRUCTION = 1e-12

#: Half a unit in the last digit of the paper's two-digit numbers (eq. 24 and its weights,
#: footnote 1; the singular values of Fig. 2): the rounding error of each printed entry.
HALF_UNIT_TWO_DIGITS = 0.005

#: Weyl's inequality: rounding each of the 42 entries of eq. (24) by at most
#: ``HALF_UNIT_TWO_DIGITS`` moves every singular value by at most the Frobenius norm of
#: the rounding error, ``HALF_UNIT_TWO_DIGITS * sqrt(42)``.
ATOL_EQ24_SINGULAR_VALUES = HALF_UNIT_TWO_DIGITS * 42**0.5

#: The norm of a 3-vector of eq. (24) (a joint axis) moves by at most
#: ``HALF_UNIT_TWO_DIGITS * sqrt(3)`` under that rounding.
ATOL_EQ24_AXIS_NORMS = HALF_UNIT_TWO_DIGITS * 3**0.5

#: Weights achieved by an exact 7R design for the printed Section III.C weights: within
#: one unit of their last printed digit.
ATOL_EQ24_WEIGHTS = 0.01

#: A computed 7R design agrees with the two-digit eq. (24), after the best rotation and
#: column signs, when no entry differs by more than one unit in the last printed digit
#: (rounding of the printed entries plus the rotation fitted to them).
ATOL_EQ24_ENTRIES = 0.01

#: Checks of an exact 7R design (singular values, revolute columns, realized Jacobian): its
#: residual is at most ``ATOL_EXACT_7R``; rows allow the realization tolerance.
ATOL_7R_CHECKS = ATOL_REALIZATION

#: Twist angles of a realized positioning robot compared with +-90 degrees (degrees).
ATOL_TWIST_DEG = 1e-9

#: Objectives reached by the multiple-failure optimizer (Section III.D.2): the smoothing
#: continuation ends at ``MU_FINAL = 1e-9``; also the acceptance tolerance for recovering
#: eq. (15)/(29) with ``k = 1``.
ATOL_OPTIMIZED_OBJECTIVE = 1e-8

#: Geometry of an optimized multiple-failure design: an objective deficit ``delta`` allows
#: a column error of order ``delta`` along kinks and ``sqrt(delta)`` along smooth
#: directions (about 1e-8 here).
ATOL_OPTIMIZED_GEOMETRY = 1e-6

#: Angles between the column lines of an optimized design, degrees
#: (``ATOL_OPTIMIZED_GEOMETRY`` in radians, rounded up).
ATOL_OPTIMIZED_ANGLE_DEG = 1e-4

#: Link lengths of a sweep grid are equal, and a design lies on a line or a region boundary
#: of the ``(l1, l2)`` plane (``l3 = 0.4``, Fig. 5(b)'s line), to this.
ATOL_GRID = 1e-9

#: Level sets of a quantity over the grid (``l1 + l2``, ``l1``, ``l2``) are told apart
#: after rounding the quantity to this many decimals.
DECIMALS_LEVEL_SET = 9

#: Fig. 4: designs whose objective is within this of the best form the optimal family. It
#: is above the sampling error of the maximum (about 5e-4 at the paper's resolution) and
#: below the gap to the nearest design off the line ``l3 = 0.4`` (about 5e-3).
ATOL_SWEEP_FAMILY = 1e-3

#: Fig. 5(a): "a function of l1 + l2" holds for the equal case to this fraction of the
#: component's range (the middle of each level set lies slightly below its ends: about 2 %
#: at the paper's resolution, 1.5 % on the coarse test grid).
RTOL_DEPENDENCE_FIG5A = 0.03

#: Fig. 5(b)-(d): the other functional dependences hold to the sampling error, this
#: fraction of the component's range (0.1 % or better at either resolution).
RTOL_DEPENDENCE = 0.002

#: Fig. 6: joint angles compared with the paper's, degrees (the paper prints whole degrees
#: and its two configurations put the end effector at radii 0.403 and 0.407; manifold
#: samples are at most 2 degrees apart).
ATOL_FIG6_CONFIG_DEG = 3.0

#: Fig. 6: the paper's configurations of the four cases are "very close" (5 degrees
#: apart); ours must stay within this largest joint-angle difference (degrees).
FIG6_MAX_SPREAD_DEG = 10.0

#: Fig. 7: "quite different" configurations: the largest joint-angle difference between
#: two cases' configurations is at least four times that of the paper's Fig. 6 (degrees).
FIG7_MIN_SPREAD_DEG = 20.0

#: Spatial failure-tolerant workspace: the screw (product-of-exponentials) form read from a
#: chain's Jacobian at q = 0 must reproduce its forward kinematics to this, relative to the
#: chain's size (:func:`ftdesign.ftw.spatial.spatial_workspace`).
ATOL_SCREW_FORM = 1e-9

#: Spatial failure-tolerant workspace: a voxel centre is reachable when the inverse
#: kinematics brings the end effector within this fraction of a voxel edge of it.
RTOL_IK_MEMBERSHIP = 1e-3


# --- Planar failure-tolerant workspace (ftdesign.ftw) ------------------------------------

#: A joint range may exceed its largest width (a full turn, 2 pi, for the family study's
#: revolute joints) by this much, in radians or metres: a range typed as 360 degrees comes
#: back from the conversion to radians a few ulps wide of 2 pi
#: (:func:`ftdesign.checks.check_joint_limits` with ``max_width``).
ATOL_JOINT_RANGE = 1e-12

#: Angles (radians) within this of a joint-range end count as inside the range; arcs shorter
#: than this are ignored (they are the coincident ends of two boundary circles).
ATOL_FTW_ANGLE = 1e-12

#: Relative length tolerance of the planar membership tests: a cosine within this of
#: [-1, 1] is reachable, and a link shorter than this times the total length is dropped.
ATOL_FTW_LENGTH = 1e-12

# --- Optimal families characterized globally (ftdesign.family) ---------------------------

#: Two family members are the same robot when their keys (Gram matrix over its largest
#: entry, then the joint weights; :func:`ftdesign.family.gram_key`) agree to this in the
#: max norm. Loose enough for Jacobians built to 1e-8 (a 2 x 4 isotropic design), tight
#: enough to separate any two sign patterns of a non-degenerate design.
RTOL_FAMILY_KEY = 1e-6

#: Spatial keys are rounded to this many decimals before the smallest of the sign- and
#: mirror-equivalent forms is picked (so that rounding noise cannot change the pick).
DECIMALS_FAMILY_KEY = 6

#: Spatial failure-tolerant workspace: a task point is reached when the inverse kinematics
#: brings the end effector within this fraction of the chain's size of it
#: (:func:`ftdesign.ftw.spatial.spatial_tasks`).
TASK_RTOL = 1e-6

#: Task completion (``ftdesign.completion``): slack of the elbow cosine of a two-link
#: inverse kinematics, so that a waypoint exactly on a reach circle stays reachable.
ATOL_COMPLETION_COS = 1e-12

#: Task completion: slack on the joint step bound and the joint limits (radians or metres),
#: so that a step exactly at the bound is allowed.
ATOL_COMPLETION_STEP = 1e-9

#: Task completion: a given trajectory must reach its waypoints to this distance (metres,
#: relative to the arm's reach).
RTOL_COMPLETION_TRACK = 1e-6

#: Task completion, spatial arms: every configuration of a recovery counted in the lower
#: bound reaches its waypoint to this, checked by the chain's own forward kinematics
#: (metres for positions, radians of rotation angle for poses).
ATOL_COMPLETION_FK = 1e-6

#: Task completion, spatial arms: the inverse kinematics stops once the task error is at
#: most this (metres / radians), far inside :data:`ATOL_COMPLETION_FK`.
ATOL_COMPLETION_IK = 1e-10

#: Task completion, spatial arms: a waypoint is proven out of the locked arm's reach only
#: when it lies beyond the reach bound by more than this times (1 + the bound, in metres),
#: which covers the rounding of the forward kinematics the bound is built from.
RTOL_COMPLETION_REACH = 1e-9

# --- Velocity polytopes and the guaranteed speed (ftdesign.velocity) ---------------------

#: A guaranteed speed below this times the polytope's extent ``sum_j ||J_j||
#: max(|qdot_min,j|, qdot_max,j)`` is the rounding residue of a flat polytope (the remaining
#: columns lost rank): it is reported as exactly 0.
RTOL_SPEED_ZERO = 1e-12

#: An (m-1)-subset of generators whose generalized cross product is shorter than this times
#: the product of their lengths spans no hyperplane: it gives no facet normal. (Any unit
#: direction bounds the inscribed radius from above, so a normal kept near this threshold
#: cannot make the guaranteed speed too small.)
RTOL_FACET_NORMAL = 1e-12

#: Two unit facet normals closer than this are one facet; a point within this times the
#: polytope's extent of a facet lies on it (vertex enumeration of a single polytope).
ATOL_POLYTOPE = 1e-10

#: Stopping tolerance of the bounded least squares of the velocity jump
#: (:func:`scipy.optimize.lsq_linear`), and how far a given joint velocity may lie outside
#: its limits, relative to the limit, before it is refused.
TOL_VELOCITY_JUMP = 1e-12
