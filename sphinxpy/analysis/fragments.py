"""Fragments of a run: connected sets of intact particles (friends of friends).

Holds :func:`read_particles` (the particle arrays a fragment analysis needs,
from a ``.vtp`` snapshot or a ``restart_*.h5`` checkpoint),
:func:`fragment_labels` (the friends-of-friends partition),
:func:`find_fragments` (the partition with the count, mass, centre of mass,
centre-of-mass velocity, material and mean damage of every fragment and of the
dust) and :func:`cumulative_mass_distribution` (the number of fragments of
mass at least m).

Definition
----------
A particle is *intact* when its scalar damage D (in [0, 1]; 0 when the file
has no ``damage`` array) is below a threshold D_t (default 1: only fully
damaged particles are left out, as miluphcuda does); the others are *dust*.
Two intact particles i, j are *linked* when

    |r_i - r_j| <= b (h_i + h_j) / 2,

b being the link length in units of the smoothing length (default 1), and
when the pair is not among the broken bonds.  Fragments are the connected
components of the link graph: i and j are in one fragment when a chain of
links joins them.  The partition is found in O(N) with a k-d tree and a
sparse connected-components pass (no loop over particles).

Fragment counts are meaningful only when the particles far outnumber the
fragments: a fragment of a few particles is at the resolution limit.

Units are those of the files: cm, g, us (velocities in cm/us).

References
----------
M. Davis, G. Efstathiou, C. S. Frenk and S. D. M. White (1985), "The evolution
of large-scale structure in a universe dominated by cold dark matter",
Astrophys. J. 292, 371 (the friends-of-friends group finder).  The same
definition on damaged SPH bodies (links within a multiple of h between
particles that are not fully damaged) is that of the fragment tools of the
Spheral and miluphcuda codes.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

__all__ = ["Particles", "Groups", "Fragments", "read_particles", "fragment_labels",
           "find_fragments", "cumulative_mass_distribution", "DEFAULT_LINK",
           "DEFAULT_DAMAGE_THRESHOLD"]

DEFAULT_LINK = 1.0
"""Link length b in units of the pair smoothing length (h_i + h_j)/2."""
DEFAULT_DAMAGE_THRESHOLD = 1.0
"""Particles with damage D >= this are dust (1: only the fully damaged ones)."""

_QUERY_CHUNK = 1 << 16          # query points per k-d tree call: bounds the pair buffer
_VTP_FIELDS = {"v": "velocity", "m": "mass", "h": "smoothing_length", "mat": "material"}
_RESTART_FIELDS = ("x", "v", "m", "h", "mat")


@dataclass
class Particles:
    """The per-particle arrays of one snapshot that a fragment analysis reads.

    Attributes
    ----------
    x : ndarray, shape (n, 3)
        Positions [cm] (unused coordinates zero in 1d and 2d).
    v : ndarray, shape (n, 3)
        Velocities [cm/us].
    m : ndarray, shape (n,)
        Masses [g].
    h : ndarray, shape (n,)
        Smoothing lengths [cm].
    mat : ndarray of int, shape (n,)
        Material index (0-based, deck order).
    damage : ndarray, shape (n,)
        Scalar damage D in [0, 1] [1]; zeros when the file has none.
    ids : ndarray of int64, shape (n,)
        Particle ids: the file's ``id`` array, else the particle index.
    time : float
        Simulation time of the snapshot [us].
    ndim : int
        Space dimensions of the run (1, 2 or 3).
    material_names : list of str
        Name of each material index (``material <k>`` when the file has none).
    source : Path
        The file read.
    has_damage, has_ids : bool
        Whether the file holds a ``damage`` / ``id`` array.
    broken : ndarray of int64, shape (k, 2), or None
        Particle-id pairs of the broken bonds a restart file holds (the damage package's
        ``bonds``), None when it holds none.
    """

    x: np.ndarray
    v: np.ndarray
    m: np.ndarray
    h: np.ndarray
    mat: np.ndarray
    damage: np.ndarray
    ids: np.ndarray
    time: float
    ndim: int
    material_names: list = field(default_factory=list)
    source: Path = Path("<memory>")
    has_damage: bool = False
    has_ids: bool = False
    broken: np.ndarray | None = None

    @property
    def n(self) -> int:
        """Number of particles."""
        return int(self.m.shape[0])


@dataclass
class Groups:
    """Totals of some groups of particles (the fragments, or the dust as one group).

    Attributes
    ----------
    count : ndarray of int, shape (k,)
        Particles in each group.
    mass : ndarray, shape (k,)
        Mass of each group [g].
    com : ndarray, shape (k, 3)
        Centre of mass [cm] (NaN for an empty group).
    vcom : ndarray, shape (k, 3)
        Centre-of-mass velocity, momentum / mass [cm/us] (NaN for an empty group).
    mean_damage : ndarray, shape (k,)
        Mass-weighted mean damage [1] (NaN for an empty group).
    material_fraction : ndarray, shape (k, nmat)
        Mass fraction of each material [1] (NaN for an empty group).
    """

    count: np.ndarray
    mass: np.ndarray
    com: np.ndarray
    vcom: np.ndarray
    mean_damage: np.ndarray
    material_fraction: np.ndarray

    def __len__(self) -> int:
        return int(self.count.shape[0])


@dataclass
class Fragments:
    """The fragments of a snapshot and its dust.

    Attributes
    ----------
    labels : ndarray of int, shape (n,)
        Fragment of each particle, 0 for the most massive fragment, 1 for the
        next, ...; -1 for dust.
    fragments : Groups
        One row per fragment, by decreasing mass.
    dust : Groups
        One row: the particles with damage at or above the threshold.
    link : float
        Link length b [units of (h_i + h_j)/2].
    damage_threshold : float
        Damage at and above which a particle is dust [1].
    n_cut : int
        Links removed because their pair is a broken bond.
    """

    labels: np.ndarray
    fragments: Groups
    dust: Groups
    link: float
    damage_threshold: float
    n_cut: int = 0

    @property
    def total_mass(self) -> float:
        """Mass of all particles, fragments and dust [g]."""
        return float(self.fragments.mass.sum() + self.dust.mass.sum())


# ---------------------------------------------------------------- reading

def read_particles(path) -> Particles:
    """Read the arrays of a fragment analysis from a ``.vtp`` or restart ``.h5`` file.

    Parameters
    ----------
    path : str or Path
        A ``particles_*.vtp`` snapshot (point data ``velocity``, ``mass``,
        ``smoothing_length``, ``material``, optional ``damage`` and ``id``;
        field data ``TIME`` [us], ``NDIM``) or a sphinxpy restart file
        (``/particles/x, v, m, h, mat``, optional ``damage`` and ``id``;
        ``/materials/names``; root attributes ``time`` [us], ``ndim``).

    Returns
    -------
    Particles

    Raises
    ------
    ValueError
        On a file of another kind, an unreadable or damaged file, or missing
        arrays; the message is one line naming the file.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"particle file '{path}' not found")
    if path.suffix == ".vtp":
        return _read_vtp(path)
    if path.suffix == ".h5":
        return _read_restart(path)
    raise ValueError(f"'{path}' is neither a .vtp snapshot nor a restart .h5 file")


def _particles(path, arrays, time, ndim, material_names) -> Particles:
    """A checked :class:`Particles` from name -> array (``damage``, ``id`` optional)."""
    n = np.asarray(arrays["m"]).shape[0]
    shapes = {"x": (n, 3), "v": (n, 3), "m": (n,), "h": (n,), "mat": (n,),
              "damage": (n,), "id": (n,)}
    for name, array in arrays.items():
        if np.shape(array) != shapes[name]:
            raise ValueError(f"'{path}': array '{name}' has shape {np.shape(array)}, "
                             f"expected {shapes[name]}; the file is damaged")
    h = np.asarray(arrays["h"], dtype=np.float64)
    if n and not np.all(np.isfinite(h) & (h > 0)):
        raise ValueError(f"'{path}': smoothing lengths must be positive and finite")
    mat = np.asarray(arrays["mat"], dtype=np.int64)
    nmat = int(mat.max()) + 1 if n else 0
    names = list(material_names or [])
    names += [f"material {k}" for k in range(len(names), nmat)]
    return Particles(
        x=np.asarray(arrays["x"], dtype=np.float64), v=np.asarray(arrays["v"], dtype=np.float64),
        m=np.asarray(arrays["m"], dtype=np.float64), h=h, mat=mat,
        damage=np.asarray(arrays.get("damage", np.zeros(n)), dtype=np.float64),
        ids=np.asarray(arrays.get("id", np.arange(n)), dtype=np.int64),
        time=float(time), ndim=int(ndim), material_names=names, source=Path(path),
        has_damage="damage" in arrays, has_ids="id" in arrays)


def _read_vtp(path: Path) -> Particles:
    """:class:`Particles` of a ``.vtp`` snapshot; material names from a restart beside it."""
    import pyvista
    from sphinxpy.io.vtkout import quiet_vtk

    quiet_vtk()
    with warnings.catch_warnings():           # pyvista warns on top of VTK's error
        warnings.simplefilter("ignore")
        mesh = pyvista.read(path)
    if mesh.n_points == 0:
        raise ValueError(f"'{path}' is not a readable VTK PolyData file or holds no particle")
    missing = [name for name in _VTP_FIELDS.values() if name not in mesh.point_data.keys()]
    if missing:
        raise ValueError(f"'{path}' lacks point data {', '.join(missing)}; give a "
                         "particles_*.vtp file written by sphinxpy")
    arrays = {key: np.asarray(mesh.point_data[name]) for key, name in _VTP_FIELDS.items()}
    arrays["x"] = np.asarray(mesh.points)
    for name in ("damage", "id"):
        if name in mesh.point_data.keys():
            arrays[name] = np.asarray(mesh.point_data[name])
    time = mesh.field_data["TIME"][0] if "TIME" in mesh.field_data.keys() else np.nan
    ndim = mesh.field_data["NDIM"][0] if "NDIM" in mesh.field_data.keys() else 3
    return _particles(path, arrays, time, ndim, _neighbour_material_names(path.parent))


def _neighbour_material_names(folder: Path) -> list:
    """Material names of the newest readable restart file in ``folder`` (else none)."""
    import h5py
    for restart in sorted(folder.glob("restart_*.h5"), reverse=True):
        try:
            with h5py.File(restart, "r") as f:
                return [str(s) for s in f["materials/names"].asstr()[()]]
        except (OSError, KeyError, ValueError, TypeError):
            continue
    return []


def _read_restart(path: Path) -> Particles:
    """:class:`Particles` of a sphinxpy restart file, read with h5py."""
    import h5py
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise ValueError(f"'{path}' is not a readable HDF5 file ({exc})") from None
    with f:
        if f.attrs.get("format") != "sphinxpy-restart" or not f.attrs.get("complete", False):
            raise ValueError(f"'{path}' is not a complete sphinxpy restart file")
        try:
            group = f["particles"]
            arrays = {name: group[name][()] for name in _RESTART_FIELDS}
            arrays.update({name: group[name][()] for name in ("damage", "id") if name in group})
            if "damage" not in arrays and "dcbrt" in group:     # the damage package's D^(1/3)
                arrays["damage"] = group["dcbrt"][()] ** 3
            broken = None
            if "bonds" in group and group["bonds"].size:
                from sphinxpy.physics.damage import broken_pairs
                broken = broken_pairs(arrays.get("id", np.arange(arrays["m"].shape[0])),
                                      group["bonds_start"][()], group["bonds"][()])
            names = ([str(s) for s in f["materials/names"].asstr()[()]]
                     if "materials/names" in f else [])
            time, ndim = float(f.attrs["time"]), int(f.attrs["ndim"])
        except (KeyError, OSError, ValueError, TypeError) as exc:
            raise ValueError(f"'{path}' is damaged or lacks particle arrays "
                             f"({type(exc).__name__}: {exc})") from None
    particles = _particles(path, arrays, time, ndim, names)
    particles.broken = broken
    return particles


# ---------------------------------------------------------------- partition

def _candidate_links(x, h, link):
    """Index pairs (i, j) of particles with |r_ij| <= link (h_i + h_j)/2, i != j.

    Particles are put in bands of smoothing length, band k holding
    h in [h_min 2^k, h_min 2^(k+1)); a pair is found from the band of its
    larger h, whose members search the whole tree to ``link`` times their
    largest h (the pair criterion is at most link max(h_i, h_j)).  So a few
    particles of large h do not widen the search of all the others.  Pairs
    within a band are kept once (i < j).
    """
    tree = cKDTree(x)
    band = np.floor(np.log2(h / h.min())).astype(np.int64)
    found = []
    for k in np.unique(band):                                  # per band, not per particle
        members = np.flatnonzero(band == k)
        reach = link * h[members].max()
        for chunk in np.array_split(members, -(-members.size // _QUERY_CHUNK)):
            pairs = cKDTree(x[chunk]).sparse_distance_matrix(tree, reach, output_type="ndarray")
            i, j = chunk[pairs["i"]], pairs["j"]
            keep = ((band[j] < k) | ((band[j] == k) & (i < j))) & \
                (pairs["v"] <= link * 0.5 * (h[i] + h[j]))
            found.append(np.column_stack([i[keep], j[keep]]))
    return np.concatenate(found) if found else np.empty((0, 2), dtype=np.int64)


def _pair_keys(pairs, n):
    """One int64 key per unordered index pair: min * n + max."""
    pairs = np.sort(np.asarray(pairs, dtype=np.int64).reshape(-1, 2), axis=1)
    return pairs[:, 0] * n + pairs[:, 1]


def fragment_labels(x, h, link=DEFAULT_LINK, intact=None, broken=None):
    """Friends-of-friends partition: component of each intact particle, -1 for the others.

    Parameters
    ----------
    x : array_like, shape (n, 3)
        Positions [cm].
    h : array_like, shape (n,)
        Smoothing lengths [cm], positive.
    link : float, optional
        Link length b [units of (h_i + h_j)/2]: intact i and j are linked when
        |r_i - r_j| <= b (h_i + h_j)/2.
    intact : array_like of bool, shape (n,), optional
        Particles that may link (default: all).
    broken : array_like of int, shape (k, 2), optional
        Index pairs (0-based, either order) whose link is cut.

    Returns
    -------
    labels : ndarray of int64, shape (n,)
        Component numbers 0, 1, ... (in no particular order) of the intact
        particles; -1 for the others.
    n_cut : int
        Links removed because they are in ``broken``.
    """
    x, h = np.asarray(x, dtype=np.float64), np.asarray(h, dtype=np.float64)
    if not link > 0:
        raise ValueError(f"link length must be positive, got {link!r}")
    n = x.shape[0]
    members = np.flatnonzero(np.ones(n, bool) if intact is None else np.asarray(intact, bool))
    labels = np.full(n, -1, dtype=np.int64)
    if members.size == 0:
        return labels, 0
    pairs = members[_candidate_links(x[members], h[members], link)]
    n_cut = 0
    if broken is not None and len(broken):
        cut = np.isin(_pair_keys(pairs, n), _pair_keys(broken, n))
        n_cut, pairs = int(cut.sum()), pairs[~cut]
    local = np.full(n, -1, dtype=np.int64)
    local[members] = np.arange(members.size)
    graph = coo_matrix((np.ones(len(pairs), dtype=np.int8),
                        (local[pairs[:, 0]], local[pairs[:, 1]])),
                       shape=(members.size, members.size))
    _, labels[members] = connected_components(graph, directed=False)
    return labels, n_cut


def _indices_of_ids(ids, pairs, source):
    """Particle indices of the id pairs ``pairs`` (k, 2); ValueError for an unknown id."""
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    order = np.argsort(ids, kind="stable")
    sorted_ids = ids[order]
    if np.any(sorted_ids[1:] == sorted_ids[:-1]):
        raise ValueError(f"'{source}': particle ids are not unique")
    where = np.searchsorted(sorted_ids, pairs)
    known = where < len(ids)
    known[known] = sorted_ids[where[known]] == pairs[known]
    if not known.all():
        raise ValueError(f"broken pair id {pairs[~known][0]} is not a particle of '{source}' "
                         f"({np.count_nonzero(~known)} unknown ids)")
    return order[where]


def _group_totals(labels, k, p: Particles) -> Groups:
    """Totals of groups 0..k-1 given by ``labels`` (other labels ignored)."""
    sel = (labels >= 0) & (labels < k)
    g, m = labels[sel], p.m[sel]
    nmat = len(p.material_names)

    def mass_sum(weights):
        return np.bincount(g, weights=m * weights, minlength=k).astype(np.float64)

    count = np.bincount(g, minlength=k)
    mass = mass_sum(1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        per_mass = 1.0 / mass
        com = np.column_stack([mass_sum(p.x[sel, c]) for c in range(3)]) * per_mass[:, None]
        vcom = np.column_stack([mass_sum(p.v[sel, c]) for c in range(3)]) * per_mass[:, None]
        damage = mass_sum(p.damage[sel]) * per_mass
        by_material = (np.bincount(g * nmat + p.mat[sel], weights=m, minlength=k * nmat)
                       .reshape(k, nmat) * per_mass[:, None])
    return Groups(count, mass, com, vcom, damage, by_material)


def find_fragments(particles: Particles, link=DEFAULT_LINK,
                   damage_threshold=DEFAULT_DAMAGE_THRESHOLD, broken_ids=None) -> Fragments:
    """Fragments of a snapshot (friends of friends on intact particles) and their totals.

    Parameters
    ----------
    particles : Particles
        The snapshot (e.g. from :func:`read_particles`).
    link : float, optional
        Link length b [units of (h_i + h_j)/2].
    damage_threshold : float, optional
        Particles with damage D >= this are dust [1].
    broken_ids : array_like of int, shape (k, 2), optional
        Particle-id pairs (``particles.ids``) whose bond is broken: their link is cut.

    Returns
    -------
    Fragments
        Labels by decreasing fragment mass, per-fragment totals and the dust.

    Raises
    ------
    ValueError
        On a non-positive link length or a broken pair naming an unknown id.
    """
    p = particles
    broken = None if broken_ids is None else _indices_of_ids(p.ids, broken_ids, p.source)
    raw, n_cut = fragment_labels(p.x, p.h, link, p.damage < damage_threshold, broken)
    k = int(raw.max()) + 1 if raw.size else 0
    mass = np.bincount(raw[raw >= 0], weights=p.m[raw >= 0], minlength=k)
    rank = np.empty(k, dtype=np.int64)
    rank[np.lexsort((np.arange(k), -mass))] = np.arange(k)
    labels = np.where(raw >= 0, rank[np.maximum(raw, 0)], -1)
    return Fragments(labels=labels, fragments=_group_totals(labels, k, p),
                     dust=_group_totals(np.where(labels < 0, 0, -1), 1, p),
                     link=float(link), damage_threshold=float(damage_threshold), n_cut=n_cut)


def cumulative_mass_distribution(masses):
    """Cumulative fragment mass distribution N(>= m): fragments of mass m or more.

    Parameters
    ----------
    masses : array_like, shape (k,)
        Fragment masses [g].

    Returns
    -------
    m : ndarray, shape (k,)
        The masses by decreasing value [g].
    count : ndarray of int, shape (k,)
        count[i] = number of fragments of mass >= m[i] (ties share the larger count).
    """
    m = np.sort(np.asarray(masses, dtype=np.float64))[::-1]
    return m, len(m) - np.searchsorted(m[::-1], m, side="left")
