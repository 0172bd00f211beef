"""The lumped torsional model of the re-circulating rig, built from a data file.

The rig is a list of rotating elements (inertia, and a base radius for gears)
and a list of connections between them (shafts/joints and external gear
meshes), as in ``data/rig_table4.yaml``. All angles are positive in the same
sense (docs/model.md, section 4.1), so

- a shaft or joint between ``a`` and ``b`` stores ``k (theta_a - theta_b)^2 / 2``
  (coupling vector ``v = (1, -1)`` at ``(a, b)``);
- an external mesh between ``a`` and ``b`` stores ``k (r_a theta_a + r_b theta_b)^2 / 2``
  (coupling vector ``v = (r_a, r_b)``, stiffness along the line of action).

Each connection contributes ``k v v^T`` to K and ``c v v^T`` to C with
``c = 2 zeta sqrt(k m_eq)``, ``m_eq = 1 / sum(v_i^2 / J_i)``: the damper that
gives the connection's two-inertia oscillator the damping ratio ``zeta``.

The file is in the units of the paper's table 4 (inertia kg m^2, base radius
mm, torsional stiffness MN m/rad, mesh stiffness MN/m); :func:`load_rig`
converts to SI once, and everything else in this package works in SI.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.config import ConfigError, parse_yaml, read_text

#: Connection kinds and the factor that converts the file's stiffness to SI.
STIFFNESS_TO_SI = {"shaft": 1.0e6, "mesh": 1.0e6}  # MN m/rad -> N m/rad, MN/m -> N/m
TEST_ROLE = "test"

_ELEMENT_KEYS = {"id", "inertia", "kind", "base_radius_mm", "role"}
_CONNECTION_KEYS = {"between", "kind", "stiffness", "damping_ratio", "role"}


class RigError(ValueError):
    """The rig file is not a valid rig (names the element or connection at fault)."""


@dataclass(frozen=True)
class Element:
    """One rotating inertia of the rig.

    Attributes
    ----------
    id
        Element number as in the rig file (table 4 numbering, 1 = motor).
    inertia_kg_m2
        Polar mass moment of inertia (kg m^2).
    kind
        ``motor``, ``joint``, ``gear``, ... (free text; only gears need a radius).
    base_radius_m
        Base-circle radius (m) for gears, else ``None``.
    role
        ``"test"`` for the gears under test, else ``None``.
    """

    id: int
    inertia_kg_m2: float
    kind: str
    base_radius_m: float | None = None
    role: str | None = None


@dataclass(frozen=True)
class Connection:
    """A spring-damper between two elements.

    Attributes
    ----------
    a, b
        Element ids (order as in the file: ``a`` first in the coupling vector).
    kind
        ``"shaft"`` (torsional, stiffness N m/rad) or ``"mesh"`` (external gear
        mesh, stiffness N/m along the line of action).
    stiffness
        SI stiffness (N m/rad for shafts, N/m for meshes).
    damping_ratio
        Damping ratio of the connection's own two-inertia oscillator (-).
    role
        ``"test"`` for the test mesh, else ``None``.
    """

    a: int
    b: int
    kind: str
    stiffness: float
    damping_ratio: float
    role: str | None = None

    @property
    def label(self) -> str:
        """Human name used in messages and tables, e.g. ``mesh 11-12``."""
        return f"{self.kind} {self.a}-{self.b}"


@dataclass(frozen=True)
class Rig:
    """The rig: elements (rows of M, K, C in this order) and connections."""

    elements: tuple[Element, ...]
    connections: tuple[Connection, ...]
    _rows: dict[int, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_rows", {e.id: i for i, e in enumerate(self.elements)})

    @property
    def n_dof(self) -> int:
        """Number of rotational degrees of freedom."""
        return len(self.elements)

    @property
    def ids(self) -> tuple[int, ...]:
        """Element ids in row order."""
        return tuple(e.id for e in self.elements)

    def index(self, element_id: int) -> int:
        """0-based row of element ``element_id`` in M, K, C."""
        try:
            return self._rows[element_id]
        except KeyError:
            raise RigError(f"unknown element id {element_id}") from None

    def element(self, element_id: int) -> Element:
        """The element with id ``element_id``."""
        return self.elements[self.index(element_id)]

    @property
    def test_mesh_index(self) -> int:
        """Position of the test mesh in :attr:`connections`."""
        return next(i for i, c in enumerate(self.connections) if c.role == TEST_ROLE)

    @property
    def test_mesh(self) -> Connection:
        """The test mesh (the connection with role ``test``)."""
        return self.connections[self.test_mesh_index]

    @property
    def inertias(self) -> np.ndarray:
        """Element inertias (kg m^2) in row order."""
        return np.array([e.inertia_kg_m2 for e in self.elements])


@dataclass(frozen=True)
class RigMatrices:
    """Assembled matrices of a rig with the test mesh at a given stiffness.

    ``K = K_rest + k_test v_test v_test^T`` and ``C = C_rest + c_test v_test v_test^T``,
    so a time integrator can add its own time-varying, nonlinear test-mesh force
    to ``K_rest``/``C_rest``.
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    K_rest: np.ndarray
    C_rest: np.ndarray
    v_test: np.ndarray
    k_test: float
    c_test: float
    ids: tuple[int, ...]


# --------------------------------------------------------------------------- loading


#: Plausible magnitudes in the file's units (kg m^2, mm, MN m/rad or MN/m): far outside
#: any machine, and they keep the SI conversion and sqrt(k m_eq) free of overflow.
_MAGNITUDE = (1e-12, 1e12)


def _number(value: Any, what: str, ranged: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RigError(f"{what} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise RigError(f"{what} must be finite, got {value!r}")
    lo, hi = _MAGNITUDE
    if ranged and value != 0 and not lo <= abs(value) <= hi:
        raise RigError(f"{what} = {value!r} is outside the plausible range {lo:g} to {hi:g}")
    return float(value)


def _element(raw: Any, pos: int) -> Element:
    if not isinstance(raw, dict):
        raise RigError(f"elements[{pos}] must be a mapping, got {raw!r}")
    extra = set(raw) - _ELEMENT_KEYS
    if extra:
        raise RigError(
            f"elements[{pos}]: unknown key(s) {sorted(extra)}; allowed: {sorted(_ELEMENT_KEYS)}"
        )
    eid = raw.get("id")
    if isinstance(eid, bool) or not isinstance(eid, int):
        raise RigError(f"elements[{pos}]: 'id' must be an integer, got {eid!r}")
    name = f"element {eid}"
    if "inertia" not in raw:
        raise RigError(f"{name}: missing 'inertia' (kg m^2)")
    inertia = _number(raw["inertia"], f"{name}: inertia (kg m^2)", ranged=True)
    if inertia <= 0:
        raise RigError(f"{name}: inertia must be > 0 kg m^2, got {inertia!r}")
    kind = str(raw.get("kind", "element"))
    radius = None
    if raw.get("base_radius_mm") is not None:
        r_mm = _number(raw["base_radius_mm"], f"{name}: base_radius_mm", ranged=True)
        if r_mm <= 0:
            raise RigError(f"{name}: base_radius_mm must be > 0 mm, got {r_mm!r}")
        radius = r_mm * 1.0e-3
    role = raw.get("role")
    return Element(eid, inertia, kind, radius, None if role is None else str(role))


def _connection(raw: Any, pos: int, elements: dict[int, Element]) -> Connection:
    if not isinstance(raw, dict):
        raise RigError(f"connections[{pos}] must be a mapping, got {raw!r}")
    extra = set(raw) - _CONNECTION_KEYS
    if extra:
        raise RigError(
            f"connections[{pos}]: unknown key(s) {sorted(extra)}; "
            f"allowed: {sorted(_CONNECTION_KEYS)}"
        )
    between = raw.get("between")
    if (
        not isinstance(between, (list, tuple))
        or len(between) != 2
        or not all(isinstance(x, int) and not isinstance(x, bool) for x in between)
    ):
        raise RigError(
            f"connections[{pos}]: 'between' must be two element ids [a, b], got {between!r}"
        )
    a, b = between
    kind = raw.get("kind")
    name = f"connections[{pos}] ({kind} {a}-{b})"
    if not isinstance(kind, str) or kind not in STIFFNESS_TO_SI:
        raise RigError(f"{name}: kind must be one of {sorted(STIFFNESS_TO_SI)}, got {kind!r}")
    for eid in (a, b):
        if eid not in elements:
            raise RigError(f"{name}: unknown element id {eid} (known: {sorted(elements)})")
    if a == b:
        raise RigError(f"{name}: connects element {a} to itself")
    if "stiffness" not in raw:
        unit = "MN m/rad" if kind == "shaft" else "MN/m"
        raise RigError(f"{name}: missing 'stiffness' ({unit})")
    k = _number(raw["stiffness"], f"{name}: stiffness", ranged=True)
    if k <= 0:
        raise RigError(f"{name}: stiffness must be > 0, got {k!r}")
    zeta = _number(raw.get("damping_ratio", 0.0), f"{name}: damping_ratio")
    if zeta < 0:
        raise RigError(f"{name}: damping_ratio must be >= 0, got {zeta!r}")
    if kind == "mesh":
        missing = [eid for eid in (a, b) if elements[eid].base_radius_m is None]
        if missing:
            raise RigError(
                f"{name}: a gear mesh needs base_radius_mm on both elements; "
                f"missing on element(s) {missing}"
            )
    role = raw.get("role")
    return Connection(
        a, b, kind, k * STIFFNESS_TO_SI[kind], zeta, None if role is None else str(role)
    )


def rig_from_dict(data: Any, source: str = "rig") -> Rig:
    """Build and check a :class:`Rig` from the parsed rig file (table-4 units).

    Raises
    ------
    RigError
        Naming the element or connection at fault.
    """
    if not isinstance(data, dict):
        raise RigError(f"{source}: top level must be a mapping with 'elements' and 'connections'")
    for key in ("elements", "connections"):
        if not isinstance(data.get(key), list) or not data[key]:
            raise RigError(f"{source}: '{key}' must be a non-empty list")
    extra = set(data) - {"elements", "connections"}
    if extra:
        raise RigError(f"{source}: unknown top-level key(s) {sorted(extra)}")

    elements: dict[int, Element] = {}
    for pos, raw in enumerate(data["elements"]):
        el = _element(raw, pos)
        if el.id in elements:
            raise RigError(f"{source}: duplicate element id {el.id}")
        elements[el.id] = el
    connections = tuple(
        _connection(raw, pos, elements) for pos, raw in enumerate(data["connections"])
    )

    tests = [c for c in connections if c.role == TEST_ROLE]
    if len(tests) != 1:
        found = ", ".join(c.label for c in tests) or "none"
        raise RigError(
            f"{source}: exactly one connection must have role '{TEST_ROLE}' (the test mesh); "
            f"found {len(tests)}: {found}"
        )
    if tests[0].kind != "mesh":
        raise RigError(f"{source}: the test connection {tests[0].label} must be a gear mesh")
    seen = set()
    for c in connections:
        pair = frozenset((c.a, c.b))
        if pair in seen:
            raise RigError(f"{source}: more than one connection between elements {c.a} and {c.b}")
        seen.add(pair)

    _check_connected(elements, connections, source)
    return Rig(tuple(elements.values()), connections)


def _check_connected(
    elements: dict[int, Element], connections: tuple[Connection, ...], source: str
):
    # A free element or a separate sub-assembly would add spurious rigid-body modes.
    neighbours: dict[int, set[int]] = {eid: set() for eid in elements}
    for c in connections:
        neighbours[c.a].add(c.b)
        neighbours[c.b].add(c.a)
    isolated = sorted(eid for eid, nb in neighbours.items() if not nb)
    if isolated:
        raise RigError(f"{source}: element(s) {isolated} are not connected to anything")
    start = next(iter(elements))
    reached = {start}
    queue = deque([start])
    while queue:
        for nb in neighbours[queue.popleft()]:
            if nb not in reached:
                reached.add(nb)
                queue.append(nb)
    apart = sorted(set(elements) - reached)
    if apart:
        raise RigError(
            f"{source}: element(s) {apart} are disconnected from element {start} "
            "(the rig must be one connected assembly)"
        )


def check_closed_loop(rig: Rig, source: str = "rig") -> None:
    """The test mesh must lie on a closed loop of connections (the re-circulating loop).

    The servo locks the test torque into that loop; in an open chain there is no
    loop to hold it (the static problem of the runs is singular). The ratios
    around the loop must also close (:func:`loop_ratios`).

    Raises
    ------
    RigError
        Naming the file and the test mesh.
    """
    test = rig.test_mesh
    neighbours: dict[int, set[int]] = {e.id: set() for e in rig.elements}
    for c in rig.connections:
        if c is not test:
            neighbours[c.a].add(c.b)
            neighbours[c.b].add(c.a)
    reached, queue = {test.a}, deque([test.a])
    while queue:
        for nb in neighbours[queue.popleft()]:
            if nb not in reached:
                reached.add(nb)
                queue.append(nb)
    if test.b not in reached:
        raise RigError(
            f"{source}: the loop is open: no chain of connections joins the test mesh's "
            f"elements {test.a} and {test.b} except {test.label} itself, so "
            "no torque can be locked in (a re-circulating rig needs the closed loop, e.g. the "
            "connection between the slave gear and the reaction gearbox)"
        )
    try:
        loop_ratios(rig)
    except RigError as err:
        raise RigError(f"{source}: {err}") from None


def load_rig(path: str | Path) -> Rig:
    """Read a rig YAML file (table-4 units) and return the checked :class:`Rig` in SI.

    Besides the checks of :func:`rig_from_dict`, the file must describe a
    re-circulating rig: the test mesh on a closed loop whose ratios close
    (:func:`check_closed_loop`).
    """
    path = Path(path)
    try:
        stat = path.stat()
        key = (str(path), stat.st_mtime_ns, stat.st_size)
    except OSError:
        key = None  # (read_text names the problem)
    if key is not None and key in _LOADED:
        return _LOADED[key]
    try:
        data = parse_yaml(read_text(path, "rig file"), str(path))
    except ConfigError as exc:
        raise RigError(str(exc)) from None
    rig = rig_from_dict(data, source=str(path))
    check_closed_loop(rig, str(path))
    if key is not None:
        _LOADED[key] = rig  # a Rig is frozen: the config checks and a run share it
    return rig


#: Rigs loaded in this process, by (path, mtime, size): the config checks read the
#: file more than once, and parsing its YAML costs more than every check together.
_LOADED: dict[tuple[str, int, int], Rig] = {}


# --------------------------------------------------------------------------- assembly


def coupling_vector(rig: Rig, conn: Connection) -> np.ndarray:
    """Deformation of ``conn`` per unit rotation of each element (length ``n_dof``).

    Shaft: ``theta_a - theta_b`` (rad); mesh: ``r_a theta_a + r_b theta_b`` (m).
    """
    v = np.zeros(rig.n_dof)
    ia, ib = rig.index(conn.a), rig.index(conn.b)
    if conn.kind == "shaft":
        v[ia], v[ib] = 1.0, -1.0
    elif conn.kind == "mesh":
        v[ia] = rig.elements[ia].base_radius_m
        v[ib] = rig.elements[ib].base_radius_m
    else:  # pragma: no cover - rejected by the loader
        raise RigError(f"unknown connection kind {conn.kind!r}")
    return v


def equivalent_mass(rig: Rig, conn: Connection) -> float:
    """``m_eq = 1 / sum(v_i^2 / J_i)`` of the connection (kg m^2 or kg)."""
    v = coupling_vector(rig, conn)
    return 1.0 / float(np.sum(v**2 / rig.inertias))


def connection_damping(rig: Rig, conn: Connection, k: float | None = None) -> float:
    """Viscous coefficient ``c = 2 zeta sqrt(k m_eq)`` of ``conn`` at stiffness ``k``.

    ``k`` defaults to the connection's own stiffness (SI). Units: N m s/rad for
    shafts, N s/m for meshes.
    """
    k = conn.stiffness if k is None else float(k)
    return 2.0 * conn.damping_ratio * math.sqrt(k * equivalent_mass(rig, conn))


def assemble(rig: Rig, k_test_N_per_m: float | None = None) -> RigMatrices:
    """Mass, stiffness and damping matrices with the test mesh at ``k_test_N_per_m``.

    Parameters
    ----------
    rig
        The rig.
    k_test_N_per_m
        Test-mesh stiffness (N/m); default: the value in the rig file. Its damper
        is recomputed from the test mesh's damping ratio at this stiffness.
    """
    n = rig.n_dof
    M = np.diag(rig.inertias)
    K_rest = np.zeros((n, n))
    C_rest = np.zeros((n, n))
    test = rig.test_mesh
    for conn in rig.connections:
        if conn is test:
            continue
        v = coupling_vector(rig, conn)
        vv = np.outer(v, v)
        K_rest += conn.stiffness * vv
        C_rest += connection_damping(rig, conn) * vv
    k_test = test.stiffness if k_test_N_per_m is None else float(k_test_N_per_m)
    if not (k_test >= 0 and math.isfinite(k_test)):
        raise RigError(f"test-mesh stiffness must be finite and >= 0 N/m, got {k_test!r}")
    v_test = coupling_vector(rig, test)
    c_test = connection_damping(rig, test, k_test)
    vv = np.outer(v_test, v_test)
    return RigMatrices(
        M=M,
        K=K_rest + k_test * vv,
        C=C_rest + c_test * vv,
        K_rest=K_rest,
        C_rest=C_rest,
        v_test=v_test,
        k_test=k_test,
        c_test=c_test,
        ids=rig.ids,
    )


def loop_ratios(rig: Rig, reference_id: int | None = None, rtol: float = 1e-9) -> np.ndarray:
    """Rigid-body mode: rotation of each element per unit rotation of the reference.

    Every connection undeformed: a shaft keeps ``theta_b = theta_a``, an external
    mesh ``theta_b = -(r_a / r_b) theta_a`` (it reverses the sense of rotation).
    The reference defaults to the motor (the element of kind ``motor``, else the
    first element).

    Raises
    ------
    RigError
        When a closed loop is kinematically inconsistent (the gear ratios around
        the loop do not multiply to one), so the rig could not turn.
    """
    if reference_id is None:
        motors = [e.id for e in rig.elements if e.kind == "motor"]
        reference_id = motors[0] if motors else rig.elements[0].id
    theta = np.full(rig.n_dof, np.nan)
    theta[rig.index(reference_id)] = 1.0
    # Propagate along connections (breadth first); each connection then is checked.
    adjacency: dict[int, list[Connection]] = {e.id: [] for e in rig.elements}
    for c in rig.connections:
        adjacency[c.a].append(c)
        adjacency[c.b].append(c)
    queue = deque([reference_id])
    while queue:
        eid = queue.popleft()
        for c in adjacency[eid]:
            other = c.b if c.a == eid else c.a
            io = rig.index(other)
            if np.isnan(theta[io]):
                theta[io] = _transfer(rig, c, eid, theta[rig.index(eid)])
                queue.append(other)
    for c in rig.connections:
        v = coupling_vector(rig, c)
        scale = float(np.sum(np.abs(v) * np.abs(theta)))
        if abs(float(v @ theta)) > rtol * scale:
            raise RigError(
                f"the loop through {c.label} does not close: the gear ratios around it "
                "are inconsistent, so the rig has no rigid-body rotation"
            )
    return theta


def check_speed(rig: Rig, ratios: np.ndarray, teeth: int, f_max_Hz: float, max_rpm: float):
    """Refuse a schedule that spins any rig shaft beyond ``max_rpm``."""
    test = rig.test_mesh
    rho11 = abs(ratios[rig.index(test.a)])
    motor_rpm = 60.0 * f_max_Hz / (teeth * rho11)
    fastest = float(np.max(np.abs(ratios))) * motor_rpm
    if fastest > max_rpm * (1 + 1e-12):
        f_allowed = max_rpm / 60.0 * teeth * rho11 / float(np.max(np.abs(ratios)))
        raise ConfigError(  # (a config error: the schedule, not the rig, is at fault)
            f"mesh frequency {f_max_Hz:g} Hz turns the fastest rig shaft at {fastest:.0f} rpm, "
            f"above dynamics.max_speed_rpm = {max_rpm:g} rpm (with {teeth} teeth the limit is "
            f"{f_allowed:.0f} Hz)"
        )


def _transfer(rig: Rig, c: Connection, from_id: int, theta_from: float) -> float:
    if c.kind == "shaft":
        return theta_from
    to_id = c.b if c.a == from_id else c.a
    return -rig.element(from_id).base_radius_m / rig.element(to_id).base_radius_m * theta_from


def with_damping(
    rig: Rig,
    *,
    test_mesh: float | None = None,
    meshes: float | None = None,
    shafts: float | None = None,
) -> Rig:
    """A copy of ``rig`` with damping ratios replaced (``None`` keeps the file's).

    Parameters
    ----------
    test_mesh
        Damping ratio of the test mesh.
    meshes
        Damping ratio of every other (slave) gear mesh.
    shafts
        Damping ratio of every shaft and joint.

    Examples
    --------
    The paper's low-damping variant for the resonance search:

    >>> low = with_damping(load_rig("data/rig_table4.yaml"), test_mesh=0.01)  # doctest: +SKIP
    """
    for name, value in (("test_mesh", test_mesh), ("meshes", meshes), ("shafts", shafts)):
        if value is not None and not (value >= 0 and math.isfinite(value)):
            raise RigError(f"damping ratio {name} must be finite and >= 0, got {value!r}")

    def new_ratio(c: Connection) -> float:
        if c.role == TEST_ROLE:
            chosen = test_mesh
        elif c.kind == "mesh":
            chosen = meshes
        else:
            chosen = shafts
        return c.damping_ratio if chosen is None else float(chosen)

    conns = tuple(replace(c, damping_ratio=new_ratio(c)) for c in rig.connections)
    return Rig(rig.elements, conns)


# --------------------------------------------------------------------------- plausibility

#: Band (Hz) of the flexible free-free natural frequencies of a torsional rig model of
#: this kind (motor, couplings, shafts, gearbox and test gears: 50 Hz to 4.3 kHz for
#: table 4). A mode outside it is an inertia or a stiffness in the wrong unit (g mm^2
#: for kg m^2 puts the modes ~3e4 times lower, N m/rad for MN m/rad 1e3 times lower).
PLAUSIBLE_MODES_HZ = (2.0, 20_000.0)
#: A connection's damping ratio must be below this (critical damping; the rig's shafts
#: and meshes have 0.001 to 0.1).
MAX_DAMPING_RATIO = 1.0
#: Density (kg/m^3) of the solid steel disk that bounds a gear's inertia.
STEEL_DENSITY = 7850.0
#: Band (mm) of the width of the solid steel disk, at the gear's outside radius, that has
#: a gear element's inertia (hub and shaft included: 23 to 100 mm for table 4).
PLAUSIBLE_DISK_WIDTH_MM = (0.5, 2000.0)
#: Outside radius of a gear taken as its base radius / cos(20 deg) for the disk above.
_TIP_OVER_BASE = 1.0 / math.cos(math.radians(20.0))
#: Band, N/(mm um), of a gear mesh's stiffness per millimetre of the narrower gear's disk
#: width above (ISO 6336-1: c_gamma ~ 20 N/(mm um) per mm of face width; the disk is at
#: least as wide as the face: 1.3 for the test mesh, 17 to 23 for the slave meshes).
PLAUSIBLE_MESH_STIFFNESS_PER_WIDTH = (0.05, 100.0)


def disk_width_mm(element: Element) -> float:
    """Width (mm) of the solid steel disk of the gear's outside radius with its inertia."""
    r = element.base_radius_m * _TIP_OVER_BASE
    return 2.0 * element.inertia_kg_m2 / (STEEL_DENSITY * math.pi * r**4) * 1e3


def natural_frequencies_hz(rig: Rig) -> np.ndarray:
    """The free-free natural frequencies (Hz) of ``rig`` without its rigid-body mode."""
    mats = assemble(rig)
    # K x = w^2 M x as the symmetric L^-1 K L^-T (M = L L^T): NumPy's LAPACK, so the
    # plausibility check of every run does not import scipy.linalg
    L_inv = np.linalg.inv(np.linalg.cholesky(mats.M))
    omega2 = np.linalg.eigvalsh(L_inv @ mats.K @ L_inv.T)
    return np.sqrt(np.clip(omega2[1:], 0.0, None)) / (2.0 * math.pi)


def check_plausible(rig: Rig, source: str = "rig", torque_Nm: float | None = None) -> None:
    """Refuse a rig no test rig of this kind can be (a unit slip, a misplaced digit).

    Every connection's damping ratio below :data:`MAX_DAMPING_RATIO`; every gear's
    inertia that of a steel disk :data:`PLAUSIBLE_DISK_WIDTH_MM` wide; every mesh's
    stiffness per mm of that width in :data:`PLAUSIBLE_MESH_STIFFNESS_PER_WIDTH`; every
    flexible natural frequency in :data:`PLAUSIBLE_MODES_HZ`; with ``torque_Nm``, every
    shaft's static twist under the locked torque at most :data:`MAX_LOOP_TWIST_RAD`.

    Raises
    ------
    RigError
        Naming the file, the element or connection, the value and the band.
    """
    for c in rig.connections:
        if c.damping_ratio >= MAX_DAMPING_RATIO:
            raise RigError(
                f"{source}: {c.label}: damping_ratio = {c.damping_ratio!r} is not plausible: a "
                f"rig's shafts and meshes are lightly damped, must be < {MAX_DAMPING_RATIO:g} "
                "(critical damping; table 4 has 0.001 to 0.05)"
            )
    lo, hi = PLAUSIBLE_DISK_WIDTH_MM
    for e in rig.elements:
        if e.base_radius_m is None:
            continue
        b = disk_width_mm(e)
        if not lo <= b <= hi:
            raise RigError(
                f"{source}: element {e.id}: inertia {e.inertia_kg_m2:.6g} kg m^2 with "
                f"base_radius_mm {e.base_radius_m * 1e3:.6g} is a solid steel disk {b:.4g} mm "
                f"wide; a gear of this kind is {lo:g} to {hi:g} mm (inertia in kg m^2 and base "
                "radius in mm?)"
            )
    lo, hi = PLAUSIBLE_MESH_STIFFNESS_PER_WIDTH
    for c in rig.connections:
        if c.kind != "mesh":
            continue
        b = min(disk_width_mm(rig.element(c.a)), disk_width_mm(rig.element(c.b)))
        per = c.stiffness / b * 1e-6  # N/m per mm of width -> N/(mm um)
        if not lo <= per <= hi:
            raise RigError(
                f"{source}: {c.label}: stiffness {c.stiffness * 1e-6:.6g} MN/m is "
                f"{per:.3g} N/(mm um) per mm of the gears' disk width ({b:.4g} mm); a steel "
                f"gear mesh is {lo:g} to {hi:g} N/(mm um) (stiffness in MN/m?)"
            )
    if torque_Nm is not None:
        for c, t in zip(rig.connections, loop_forces(rig, torque_Nm), strict=True):
            if c.kind == "shaft" and t / c.stiffness > MAX_LOOP_TWIST_RAD:
                raise RigError(
                    f"{source}: {c.label}: stiffness {c.stiffness * 1e-6:.6g} MN m/rad twists "
                    f"{t / c.stiffness:.3g} rad under the {t:.4g} N m it carries at the test "
                    f"torque {torque_Nm:g} N m; a rig shaft twists at most "
                    f"{MAX_LOOP_TWIST_RAD:g} rad (stiffness in MN m/rad?)"
                )
    f = natural_frequencies_hz(rig)
    lo, hi = PLAUSIBLE_MODES_HZ
    bad = f[(f < lo) | (f > hi)]
    if bad.size:
        raise RigError(
            f"{source}: a natural frequency of {bad[0]:.4g} Hz (free-free modes "
            f"{f.min():.4g} to {f.max():.4g} Hz) is outside {lo:g} to {hi:g} Hz, the band of "
            "a torsional test rig of this kind: an inertia (kg m^2) or a stiffness (MN m/rad, "
            "MN/m) in another unit?"
        )


#: Largest static twist (rad) of a shaft or joint under the torque locked in the loop
#: (table 4's largest is 0.00096 rad at 150 N m; a steel shaft at 100 MPa of shear
#: twists 0.0025 rad per diameter of length, so more than 0.02 rad is a shaft far
#: softer than any that carries the torque: a stiffness in N m/rad for MN m/rad).
MAX_LOOP_TWIST_RAD = 0.02


def loop_forces(rig: Rig, torque_Nm: float) -> np.ndarray:
    """Static force (N, meshes) or torque (N m, shafts) of each connection, torque locked.

    The self-stress state of the loop (no external load) with ``M / r_b`` in the test
    mesh: connections off the loop carry none.
    """
    B = np.array([coupling_vector(rig, c) for c in rig.connections])
    # the null space of B^T as scipy.linalg.null_space finds it (SVD, its rank cut-off)
    _, sv, vh = np.linalg.svd(B.T, full_matrices=True)
    tol = np.amax(sv, initial=0.0) * np.finfo(float).eps * max(B.T.shape)
    null = vh[int(np.sum(sv > tol)) :].T
    i = rig.test_mesh_index
    s = null[:, int(np.argmax(np.abs(null[i])))] if null.shape[1] else np.zeros(len(B))
    if not s[i]:
        return np.zeros(len(B))
    return np.abs(s / s[i]) * torque_Nm / rig.element(rig.test_mesh.a).base_radius_m


#: Relative tolerance between the test gears' base radii in the rig file and the
#: geometry's (table 4 gives 64.5 mm, the default pair has 64.457 mm: 0.07 %).
BASE_RADIUS_RTOL = 0.005


def check_test_gears(
    rig: Rig, teeth: tuple[int, int], base_radii_m: tuple[float, float], source: str, pair: str
) -> None:
    """The test mesh's gears must be the geometry's pair (gear a = ``test.a``, b = ``test.b``).

    Their base radii must agree with the geometry's within :data:`BASE_RADIUS_RTOL`, and
    so must their ratio with the tooth ratio ``z_b / z_a`` (the runs take the mesh
    force ``M / r_b`` and the speed of gear b from the rig file, the mesh frequency from
    the tooth count).

    Raises
    ------
    RigError
        Naming both files, the element and both radii.
    """
    test = rig.test_mesh
    r_rig = (rig.element(test.a).base_radius_m, rig.element(test.b).base_radius_m)
    for name, eid, r, r_geo, z in zip(
        "ab", (test.a, test.b), r_rig, base_radii_m, teeth, strict=True
    ):
        if abs(r - r_geo) > BASE_RADIUS_RTOL * r_geo:
            raise RigError(
                f"{source}: element {eid} (test gear {name}): base_radius_mm {r * 1e3:.6g} "
                f"differs from the geometry's gear {name} ({z} teeth, base radius "
                f"{r_geo * 1e3:.6g} mm, {pair}) by more than {100 * BASE_RADIUS_RTOL:g} %: the "
                "rig file's test mesh must be the pair the geometry builds (edit one to match "
                "the other)"
            )
    ratio_rig, ratio_geo = r_rig[1] / r_rig[0], teeth[1] / teeth[0]
    if abs(ratio_rig - ratio_geo) > 2 * BASE_RADIUS_RTOL * ratio_geo:
        raise RigError(
            f"{source}: test mesh {test.label}: base radius ratio {ratio_rig:.6g} differs from "
            f"the geometry's tooth ratio {teeth[1]}/{teeth[0]} = {ratio_geo:.6g} ({pair}) by "
            f"more than {200 * BASE_RADIUS_RTOL:g} %"
        )


def load_checked_rig(path: str | Path, torque_Nm: float | None = None) -> Rig:
    """:func:`load_rig` and :func:`check_plausible`: the rig of every run and modal job."""
    rig = load_rig(path)
    check_plausible(rig, str(path), torque_Nm)
    return rig
