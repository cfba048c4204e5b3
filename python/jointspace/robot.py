"""The :class:`Robot` façade: a robot model with numpy in and out.

Every method makes one call into the Rust core (``jointspace._core``); batches of inputs of
shape ``(..., n)`` are evaluated in Rust in parallel with the GIL released.
Conventions: SI units and radians; poses are (4, 4) arrays; Jacobian and twist rows are
``[v; w]`` (linear first); ``frame`` is ``"world"`` (spatial, Pinocchio ``WORLD``),
``"local"`` (tool axes, Craig's nJ, RTB ``jacobe``) or ``"aligned"`` (world axes at the tool
origin, Craig's 0J, RTB ``jacob0``, Pinocchio ``LOCAL_WORLD_ALIGNED``).
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core

__all__ = ["Dexterity", "DhTableResult", "Robot"]


@dataclass(frozen=True)
class Dexterity:
    """How dexterous an arm is at one configuration for a task (Craig §5.8).

    ``singular_values`` (k,), k = min(m, n); ``rank``; ``manipulability`` w = sqrt(det(J J^T));
    ``condition`` = s_max / s_min; ``isotropy`` = s_min / s_max in [0, 1]; ``determinant`` of a
    square task Jacobian (else None); ``null_space`` (n, n - rank): joint velocities that do not
    move the task; ``lost_directions`` (m, m - rank): task directions the arm cannot move in.
    """

    singular_values: np.ndarray
    rank: int
    manipulability: float
    condition: float
    isotropy: float
    determinant: float | None
    null_space: np.ndarray
    lost_directions: np.ndarray

    @property
    def singular(self) -> bool:
        """Whether the task Jacobian lost rank."""
        return self.rank < len(self.singular_values)


@dataclass(frozen=True)
class DhTableResult:
    """A DH table derived from a robot's joint axes (Craig's link-frame procedure).

    ``rows``: one dict per joint in the form :meth:`Robot.from_dh` takes (``a``, ``alpha``,
    ``d``, ``theta``, ``joint``, ``qlim``, and the link's ``m``, ``r``, ``I`` in the derived
    link frame); ``base`` (4, 4) world <- {0} and ``tool`` (4, 4) {n} <- tool, so that
    ``Robot.from_dh(t.rows, t.convention, base=t.base, tool=t.tool)`` has the robot's FK.
    """

    convention: str
    rows: list
    base: np.ndarray
    tool: np.ndarray
    text: str

    def to_robot(self, name: str | None = None) -> Robot:
        """The robot this table describes (same FK and dynamics as the original)."""
        return Robot.from_dh(self.rows, self.convention, base=self.base, tool=self.tool, name=name)

    def __str__(self) -> str:
        return self.text


class Robot(_core.Model):
    """A serial robot manipulator.

    Build one with :meth:`from_dh`, from the zoo (``jointspace.models.puma560()``) or from a
    URDF (``Robot.from_urdf``). ``rne`` is an alias of ``inverse_dynamics``; ``gravity(q)`` gives
    the torques G(q), the vector is ``gravity_vector``. The methods and properties inherited
    from the core (``jointspace._core.Model``, listed below from the binding itself) each make
    one call into Rust.
    """

    rne = _core.Model.inverse_dynamics

    @classmethod
    def from_dh(
        cls,
        rows: Sequence[Mapping[str, Any] | Sequence[Any]],
        convention: str = "standard",
        *,
        base: np.ndarray | None = None,
        tool: np.ndarray | None = None,
        name: str | None = None,
    ) -> Robot:
        """A robot from a DH table.

        ``rows``: one mapping per joint with ``a`` (m), ``alpha`` (rad), ``d`` (m), ``theta``
        (rad), ``joint`` (``"revolute"`` or ``"prismatic"``; for a revolute joint ``theta`` is
        the offset added to q, for a prismatic one ``d`` is), optional ``qlim`` (lo, hi), and
        optional dynamics ``m`` (kg), ``r`` (centre of mass in the link frame, m) and ``I``
        (3x3 about the centre of mass in link-frame axes, or RTB's (Ixx, Iyy, Izz, Ixy, Iyz,
        Ixz)); or a sequence ``[a, alpha, d, theta]`` / ``[a, alpha, d, theta, joint]``.
        ``convention``: ``"standard"`` (T = Rz(theta) Tz(d) Tx(a) Rx(alpha)) or ``"modified"``
        (Craig: T = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)). ``base``: world pose of
        frame {0}; ``tool``: tool pose in frame {n}.
        """
        return cls(_core.model_from_dh(list(rows), convention, base, tool, name))

    @classmethod
    def from_urdf(
        cls,
        path_or_string: str,
        base: str | None = None,
        tip: str | None = None,
        package_dirs: Sequence[str] | None = None,
    ) -> Robot:
        """The serial chain ``base`` -> ``tip`` (link names) of a URDF file or document.

        ``path_or_string``: a file path, or the URDF text itself (starting with ``<``).
        ``base`` defaults to the root link; ``tip`` to the end of the single branch with
        movable joints (a :class:`~jointspace.exceptions.UrdfError` lists the candidates when
        there are several, e.g. a hand with two fingers). Fixed joints are merged into their
        parent link (masses, centres of mass and inertias combined); branches off the chain
        stay attached rigidly with their joints locked at zero, so their mass counts. Every
        URDF link stays reachable as a frame (:attr:`frame_names`, :meth:`frame_pose`).
        ``package_dirs``: folders in which ``package://`` mesh names are looked up (besides
        the URDF's folder and its parents); a missing mesh is never an error.
        """
        dirs = None if package_dirs is None else [str(d) for d in package_dirs]
        return cls(_core.model_from_urdf(str(path_or_string), base, tip, dirs))

    def frame_pose(self, q: Sequence[float], name: str) -> np.ndarray:
        """World pose (4, 4) of the named frame ``name`` (e.g. a URDF link) at ``q`` (n,)."""
        return self._frame_pose(q, name)

    def dh_table(self, convention: str = "modified") -> DhTableResult:
        """The DH table of this robot derived from its joint axes at q = 0, in
        ``convention`` (``"modified"``: Craig's, or ``"standard"``), with the constant
        ``base`` and ``tool`` transforms left over, for any robot (URDF-loaded included).
        """
        rows, base, tool, text = self._dh_table(convention)
        return DhTableResult(_core.dh_convention(convention), rows, base, tool, text)

    def visuals(self) -> list[dict]:
        """Visual shapes from the URDF: dicts with ``link``, ``kind`` (mesh, box, cylinder,
        capsule, sphere), ``filename`` (as written), ``path`` (the file found, or None),
        ``placement`` (4, 4) in joint frame ``joint`` (-1: the base frame)."""
        keys = ("link", "kind", "filename", "path", "placement", "joint")
        return [dict(zip(keys, v, strict=False)) for v in self._visuals()]

    def __repr__(self) -> str:
        kinds = "".join("R" if k == "revolute" else "P" for k in self.joint_kinds)
        return f"Robot({self.name!r}, n={self.n}, joints={kinds})"

    def __str__(self) -> str:
        kinds = "".join("R" if k == "revolute" else "P" for k in self.joint_kinds)
        text = f"{self.name}: {self.n} joints ({kinds})"
        table = self._dh_text()
        return f"{text}\n{table}" if table else text

    @property
    def configurations(self) -> dict[str, np.ndarray]:
        """Named configurations, e.g. ``qz`` (zero) and ``qr`` (ready)."""
        return {name: np.array(q) for name, q in self._configurations()}

    def dh_text(self) -> str | None:
        """The DH table the robot was built from, as printable text (None if it has none)."""
        return self._dh_text()

    def link_inertials(self) -> list[tuple[float, np.ndarray, np.ndarray]]:
        """Per link: (mass kg, centre of mass (3,) m, inertia about it (3, 3) kg m^2), link frame."""
        return [(m, np.array(r), np.array(i).reshape(3, 3)) for m, r, i in self._link_inertials()]

    def with_base(self, base: np.ndarray) -> Robot:
        """A copy whose base frame {0} sits at ``base`` (4, 4) in the world."""
        return type(self)(self._with_base(base))

    def with_tool(self, tool: np.ndarray) -> Robot:
        """A copy whose tool frame sits at ``tool`` (4, 4) in the last link frame."""
        return type(self)(self._with_tool(tool))

    def with_gravity(self, gravity: Sequence[float]) -> Robot:
        """A copy with gravity ``gravity`` (3,) m/s^2 in the world frame."""
        return type(self)(self._with_gravity(tuple(float(g) for g in gravity)))

    def dexterity(self, q: Sequence[float], axes: str = "all", tol: float = 1e-9) -> Dexterity:
        """Singular values, rank, manipulability, condition number, isotropy and singular
        directions of the task Jacobian at ``q`` (aligned frame). ``axes``: ``"all"``,
        ``"trans"``, ``"rot"`` or axis names such as ``"vx vy"`` (a planar arm's position task).
        """
        s, rank, w, cond, iso, det, null, lost = self._dexterity(
            list(np.asarray(q, dtype=float).ravel()), axes, tol
        )
        return Dexterity(s, rank, w, cond, iso, det, null, lost)

    @staticmethod
    def change_frame(
        jacobian: np.ndarray, tool_pose: np.ndarray, from_frame: str, to_frame: str
    ) -> np.ndarray:
        """Re-expresses a tool Jacobian (6, n) given in ``from_frame`` in ``to_frame`` for the
        tool at world pose ``tool_pose`` (4, 4): Craig eq. 5.101 (rotate both halves) plus the
        shift of the velocity's reference point for ``"world"``."""
        return _core.change_jacobian_frame(jacobian, tool_pose, from_frame, to_frame)

    def sample_workspace(self, samples: int = 20_000, seed: int = 0) -> np.ndarray:
        """Tool positions (samples, 3) at joint vectors drawn uniformly from
        :attr:`sample_ranges` (the joint limits; unlimited revolute joints over [-pi, pi],
        prismatic over [-1, 1] m): a point cloud of the reachable workspace."""
        ranges = self.sample_ranges
        q = np.random.default_rng(seed).uniform(ranges[:, 0], ranges[:, 1], size=(samples, self.n))
        return self.fk(q)[:, :3, 3]

    # ----- inverse kinematics: ik, ik_all and ik_path are the core's (one call each, see
    # jointspace.ik for the result records) -----

    @property
    def ik_family(self) -> str | None:
        """The closed-form IK family found from the joint axes at q = 0 (``"planar-2r"``,
        ``"planar-3r"``, ``"spherical-wrist"``, ``"three-parallel"``), or None; see
        :attr:`ik_family_reason` for why there is none."""
        return self._ik_family()[0]

    @property
    def ik_family_reason(self) -> str | None:
        """Why the robot has no closed-form IK (None when it has one)."""
        return self._ik_family()[1]

    def plot(
        self,
        q: Sequence[float] | None = None,
        *,
        ax: Any = None,
        frames: bool = True,
        path: str | None = None,
    ) -> Any:
        """Draws the arm at ``q`` (default zero) as a 3-D stick figure with link frames.

        Returns the matplotlib Axes; saves a PNG when ``path`` is given.
        """
        from .plot.arm import plot_arm

        return plot_arm(
            self,
            np.zeros(self.n) if q is None else np.asarray(q, dtype=float),
            ax=ax,
            frames=frames,
            path=path,
        )

    def mbcg(self, q: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The course's M-B-C-G form at ``q`` (Craig eq. 6.60):
        tau = M qdd + B [qd_i qd_j] + C [qd_i^2] + G.

        Returns ``(M, B, C, G)`` of shapes (n, n), (n, n(n-1)/2), (n, n), (n,) — with a leading
        batch shape for ``q`` of shape (..., n). B's columns multiply qd_i qd_j for i < j in
        lexicographic order (qd1 qd2, qd1 qd3, ..., qd_{n-1} qd_n); G uses the model's gravity.
        """
        return self._mbcg(q)

    def cartesian_dynamics(
        self,
        q: Any,
        qd: Any,
        *,
        gravity: Sequence[float] | None = None,
        armature: bool = False,
        mask: Sequence[bool] | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cartesian dynamics F = Mx xdd + Vx + Gx of the tool (Craig eq. 6.98-6.99).

        F = [f; n] and xdd = [a; alpha] in world axes at the tool origin (``frame="aligned"``),
        so tau = J^T F. ``mask``: the task rows [x, y, z, wx, wy, wz] (default all six; a planar
        arm takes e.g. ``control.task_mask(robot)``). Returns ``(Mx, Vx, Gx)`` of shapes (m, m),
        (m,), (m,) for m task rows (batched with a leading shape). With J the task rows of the
        Jacobian: Mx = (J M^-1 J^T)^-1, Vx = Jbar^T V - Mx Jdot qd, Gx = Jbar^T G with the
        dynamically consistent inverse Jbar = M^-1 J^T Mx (for a square J: Mx = J^-T M J^-1).
        Raises :class:`~jointspace.exceptions.SingularError` at a singular task Jacobian, or
        when the task has more rows than the arm has joints (the message names a mask that fits).
        """
        return self._cartesian_dynamics(
            q,
            qd,
            gravity=None if gravity is None else tuple(float(v) for v in gravity),
            armature=armature,
            mask=None if mask is None else [bool(m) for m in mask],
        )

    def with_drives(self, drives: Sequence[tuple[Any, Any]]) -> Robot:
        """A copy of the robot with a DC motor and a gear per joint (Craig §9.9).

        ``drives``: one ``(DCMotor, Gear)`` (or ``(DCMotor, ratio)``) per joint, from
        ``jointspace.control``. The dynamics' rotor inertia (eta^2 I_m on M's diagonal with
        ``armature=True``) and motor damping (with ``friction=True``) become the drives' own, and
        ``jointspace.sim`` drives each joint through its motor's armature circuit and current loop.
        """
        pairs = [(motor, float(getattr(gear, "ratio", gear))) for motor, gear in drives]
        return type(self)(self._with_drives(pairs))

    def with_payload(
        self, mass: float, com: Sequence[float] = (0.0, 0.0, 0.0), inertia: Any | None = None
    ) -> Robot:
        """A copy of the robot carrying a rigid payload on its tool.

        ``mass`` kg; ``com`` (3,) its centre of mass in tool axes from the tool origin (m);
        ``inertia`` (3, 3) about that centre of mass in tool axes (kg m^2), default a point mass.
        Use it for the plant or for a controller's model to study a model mismatch.
        """
        inertia = np.zeros((3, 3)) if inertia is None else np.asarray(inertia, dtype=float)
        return type(self)(self._with_payload(float(mass), tuple(float(c) for c in com), inertia.tolist()))

    def with_scaled_masses(self, factor: float | Sequence[float]) -> Robot:
        """A copy with each link's mass and inertia scaled by ``factor`` (one, or one per link)."""
        return type(self)(self._with_scaled_masses([float(f) for f in np.atleast_1d(factor)]))


def _inherited_members() -> str:
    """The public methods and properties ``Robot`` inherits from the binding, for its docstring."""
    names = sorted(name for name in vars(_core.Model) if not name.startswith("_"))
    text = "Inherited from the core: " + ", ".join(f"``{name}``" for name in names) + "."
    return textwrap.fill(text, width=96, initial_indent="    ", subsequent_indent="    ")


Robot.__doc__ = f"{(Robot.__doc__ or '').rstrip()}\n\n{_inherited_members()}\n"
