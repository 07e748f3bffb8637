"""Commands that create atoms: read_data and create_atoms (sphere / granular atom style)."""

import math
import os

import numpy as np

from ..deck.signature import ID, Arg, Choice, File, Float, Int, Keyword, Messages, Signature, Variants, Word
from ..engine.domain import remap, set_initial_box
from ..errors import DeckError
from ..registry import command

HEADER_KEYS = {
    "atoms": 1, "atom types": 2, "xlo xhi": 2, "ylo yhi": 2, "zlo zhi": 2,
    "bonds": 1, "bond types": 2, "angles": 1, "angle types": 2,
    "dihedrals": 1, "dihedral types": 2, "impropers": 1, "improper types": 2, "xy xz yz": 3,
    "extra bond per atom": 4, "ellipsoids": 1,
}
SECTIONS = ("Atoms", "Velocities", "Masses", "Bonds", "Angles", "Dihedrals", "Impropers",
            "Pair Coeffs", "Bond Coeffs", "Angle Coeffs", "Dihedral Coeffs", "Improper Coeffs")


def sphere_mass(radius, density):
    """LIGGGHTS' rmass of a sphere (a zero radius takes the density as the mass)."""
    mass = 4.0 * math.pi / 3.0 * radius * radius * radius * density
    return np.where(radius == 0.0, density, mass)


def _strip(line):
    return line.split("#", 1)[0].strip()


def parse_data_file(path, cmd):
    if not os.path.exists(path):
        raise cmd.error(f"Cannot open file {path}")
    with open(path, encoding="utf-8", errors="replace") as fh:
        lines = fh.read().splitlines()
    header = {}
    i = 1  # the first line is a title
    while i < len(lines):
        text = _strip(lines[i])
        if not text:
            i += 1
            continue
        if text.split()[0] in SECTIONS or text in SECTIONS:
            break
        for key in sorted(HEADER_KEYS, key=len, reverse=True):
            if text.endswith(key):
                vals = text[: -len(key)].split()
                try:
                    header[key] = [float(v) for v in vals]
                except ValueError:
                    raise cmd.error(f"Invalid header line in data file: {lines[i].strip()}") from None
                # counts are whole numbers, bounds finite ones (LIGGGHTS reads them with sscanf and
                # goes on with whatever it got)
                counts = not key.endswith(("hi", "xz yz"))
                if not vals or not all(map(math.isfinite, header[key])) or (
                        counts and any(v < 0 or v != int(v) for v in header[key])):
                    raise cmd.error(f"Invalid header line in data file: {lines[i].strip()}")
                break
        else:
            raise DeckError(f"Unknown identifier in data file: {text}")
        i += 1
    sections = {}
    while i < len(lines):
        text = _strip(lines[i])
        if not text:
            i += 1
            continue
        name = text
        if name not in SECTIONS:
            raise DeckError(f"Unknown identifier in data file: {name}")
        count = None
        if name in ("Atoms", "Velocities"):
            count = int(header.get("atoms", [0])[0])
        elif name == "Masses":
            count = int(header.get("atom types", [0])[0])
        else:
            raise cmd.error(f"Data file section '{name}' is not supported by pyliggghts")
        start = i + 1
        i = _section_end(lines, start, count)
        sections[name] = _table(lines[start:i], name) if count else np.zeros((0, 0))
    return header, sections


def _section_end(lines, start, count):
    """The line after a section's ``count`` rows from ``start`` on (blank and comment lines do not
    count)."""
    i = start
    while i < len(lines) and not _strip(lines[i]):  # the blank line after the section's name
        i += 1
    block = lines[i:i + count]
    # the usual file, one row a line and nothing between them, checked by C loops (a Python test of
    # each line cost a 100 000-atom file 50 ms of its 1.3 s start-up)
    if len(block) == count and all(map(str.strip, block)) and "#" not in "\n".join(block):
        return i + count
    found = 0
    while i < len(lines) and found < count:
        found += bool(_strip(lines[i]))
        i += 1
    if found < count:
        raise DeckError("Unexpected end of data file")
    return i


def _table(lines, name):
    """A section's rows as one float array (rows x columns), parsed in numpy's C reader: a Python
    object per value would cost a 100 000-atom file about 60 MB on the way in."""
    try:
        return np.loadtxt(lines, comments="#", ndmin=2)
    except ValueError:
        what = "velocity" if name == "Velocities" else "atom"
        raise DeckError(f"Incorrect {what} format in data file") from None


def _outside(x, lo, hi, boundary):
    """Which atoms no part of the box holds: '' when all are inside, else a description."""
    finite = np.all(np.isfinite(x), axis=1)
    inside = finite.copy()
    for d in range(3):
        if boundary[d] == "f":
            inside &= (x[:, d] >= lo[d]) & (x[:, d] < hi[d])
    if inside.all():
        return ""
    n_bad = int((~finite).sum())
    n_out = int((~inside).sum()) - n_bad
    parts = ([f"{n_bad} atoms with a non-finite coordinate"] if n_bad else []) + (
        [f"{n_out} atoms outside the fixed boundaries of the box"] if n_out else [])
    return ", ".join(parts)


READ_DATA = Signature("read_data", messages=Messages(too_few="Illegal read_data command"),
                      args=(Arg("file", File()),), rest=Arg("keywords", Word(), doc="accepted, not read"))


@command("read_data", READ_DATA)
def read_data(ctx, cmd, params):
    sim = ctx.sim
    if sim.box is not None:
        raise cmd.error("Cannot read_data after simulation box is defined")
    if sim.atom_style is None:
        sim.atom_style = "sphere"
        ctx.warning("atom_style not set before read_data; using atom_style sphere")
    ctx.message("Reading data file ...")
    header, sections = parse_data_file(params.file, cmd)
    natoms = int(header.get("atoms", [0])[0])
    ntypes = int(header.get("atom types", [0])[0])
    if ntypes <= 0:
        raise cmd.error("Atom types must start from 1 for granular simulations")
    lo = np.array([header.get(k, [-0.5, 0.5])[0] for k in ("xlo xhi", "ylo yhi", "zlo zhi")])
    hi = np.array([header.get(k, [-0.5, 0.5])[1] for k in ("xlo xhi", "ylo yhi", "zlo zhi")])
    if np.any(lo >= hi):
        raise DeckError("Box bounds are invalid")
    sim.box = (lo, hi)
    sim.ntypes = ntypes
    ctx.message(f"  orthogonal box = ({lo[0]:g} {lo[1]:g} {lo[2]:g}) to ({hi[0]:g} {hi[1]:g} {hi[2]:g})")
    set_initial_box(sim)  # printed before, as LIGGGHTS prints it
    ctx.message("  1 by 1 by 1 MPI processor grid")
    arr = sections.get("Atoms")
    if natoms and arr is None:
        raise cmd.error("No Atoms section in data file")
    if arr is not None and len(arr):
        if arr.shape[1] not in (7, 10):
            raise DeckError("Incorrect atom format in data file")
        if not np.all(np.isfinite(arr[:, 0])) or np.any(arr[:, 0] != np.round(arr[:, 0])) or np.any(arr[:, 0] < 1):
            raise DeckError("Invalid atom ID in Atoms section of data file")
        if not np.all(np.isfinite(arr[:, 1])) or np.any(arr[:, 1] != np.round(arr[:, 1])):
            raise DeckError("Invalid atom type in Atoms section of data file")
        tag = arr[:, 0].astype(np.int64)
        atype = arr[:, 1].astype(np.int32)
        if np.any(atype < 1) or np.any(atype > ntypes):
            raise DeckError("Invalid atom type in Atoms section of data file")
        radius = 0.5 * arr[:, 2]
        # NaN compares false: LIGGGHTS lets a NaN radius or density through into the run
        if not np.all(radius >= 0.0) or not np.all(np.isfinite(radius)):
            raise DeckError("Invalid radius in Atoms section of data file")
        density = arr[:, 3]
        if not np.all(density > 0.0) or not np.all(np.isfinite(density)):
            raise DeckError("Invalid density in Atoms section of data file")
        image = arr[:, 7:10].astype(np.int32) if arr.shape[1] == 10 else np.zeros((len(arr), 3), dtype=np.int32)
        xyz = arr[:, 4:7].copy()
        remap(sim, xyz, image)  # Atom::data_atoms: into the box along the periodic dimensions
        unassigned = _outside(xyz, lo, hi, sim.boundary)
        if unassigned:
            # LIGGGHTS gives each atom to the process whose part of the box holds it; an atom with
            # a non-finite coordinate or outside a fixed boundary belongs to none
            raise DeckError(f"Did not assign all atoms correctly: {unassigned}")
        sim.atoms.add(x=xyz, tag=tag, type=atype, radius=radius, density=density,
                      rmass=sphere_mass(radius, density), mask=np.ones(len(arr), dtype=np.int64),
                      image=image)
        ctx.message(f"  {len(arr)} atoms")
    vel = sections.get("Velocities")
    if vel is not None and len(vel):
        if vel.shape[1] != 7:
            raise DeckError("Incorrect velocity format in data file")
        tag = sim.atoms.tag[: sim.atoms.n]
        by_tag = np.argsort(tag, kind="stable")
        if not np.all(np.isfinite(vel[:, 1:])):
            bad = int(vel[np.argmin(np.all(np.isfinite(vel[:, 1:]), axis=1)), 0])
            raise DeckError(f"Non-finite velocity in Velocities section of data file (atom {bad})")
        if not np.all(np.isfinite(vel[:, 0])) or np.any(vel[:, 0] != np.round(vel[:, 0])):
            raise DeckError("Invalid atom ID in Velocities section of data file")
        ids = vel[:, 0].astype(np.int64)
        at = np.minimum(np.searchsorted(tag[by_tag], ids), max(len(tag) - 1, 0))
        if len(tag) == 0 or np.any(tag[by_tag[at]] != ids):
            raise DeckError("Invalid atom ID in Velocities section of data file")
        rows_idx = by_tag[at]
        sim.atoms.v[rows_idx] = vel[:, 1:4]
        sim.atoms.omega[rows_idx] = vel[:, 4:7]
        ctx.message(f"  {len(vel)} velocities")
    sim.natoms_original = sim.atoms.n


_ILLEGAL_CREATE = "Illegal create_atoms command"
_YES_NO = Choice("yes", "no", message=_ILLEGAL_CREATE)
_CREATE_KEYWORDS = (
    Keyword("basis", (Int(), Int()), meta=("M", "itype"), repeat="list",
            doc="the type of the lattice's basis atom M"),
    Keyword("remap", _YES_NO, default="no", doc="single: the point mapped into a periodic box"),
    Keyword("all_in", Float(gt=0.0, message="Illegal create_atoms command, 'all_in' > 0 required"),
            default=None, doc="region: only points at least this far inside the region"),
    Keyword("units", Choice("box", "lattice", message=_ILLEGAL_CREATE), default="box"),
)
_CREATE_MESSAGES = Messages(too_few=_ILLEGAL_CREATE, missing=_ILLEGAL_CREATE, unknown=_ILLEGAL_CREATE)
_TYPE = Arg("type", Int(), doc="the atom type")


def _create_signature(style, *args):
    return Signature("create_atoms", args=(_TYPE, Arg("style", Choice(style))) + args,
                     keywords=_CREATE_KEYWORDS, messages=_CREATE_MESSAGES)


CREATE_ATOMS = Variants("create_atoms", at=1, least=2, missing=_ILLEGAL_CREATE, head=(_TYPE,), table={
    "box": _create_signature("box"),
    "region": _create_signature("region", Arg("region-ID", ID(), attr="region")),
    "single": _create_signature("single", Arg("x", Float()), Arg("y", Float()), Arg("z", Float())),
    # LIGGGHTS 3.8 seeds its generator with the word after 'random', the count, not the seed
    "random": _create_signature("random", Arg("N", Int()), Arg("seed", Word(), doc="not read by LIGGGHTS 3.8"),
                                Arg("region-ID", ID(), attr="region", doc="or NULL")),
}, unknown=_ILLEGAL_CREATE)

EPSILON = 1.0e-6
_PARK_IA, _PARK_IM = 16807, 2147483647


def _box_for_atoms(ctx, cmd):
    if ctx.sim.box is None:
        raise cmd.error("Create_atoms command before simulation box is defined")


def new_granular_atoms(sim, x, types):
    """Append atoms at ``x`` with LIGGGHTS' defaults for a new sphere (AtomVecSphere::create_atom):
    diameter 1, density 1, at rest, in group all only; ids after the largest one (tag_extend).
    Every field is given: the rows past the atoms may hold deleted atoms' values."""
    n = len(x)
    if n == 0:
        return
    first = int(sim.atoms.tag.max()) + 1 if sim.atoms.n else 1
    radius = np.full(n, 0.5)
    density = np.ones(n)
    sim.atoms.add(x=x, tag=np.arange(first, first + n, dtype=np.int64), type=np.asarray(types, dtype=np.int32),
                  radius=radius, density=density, rmass=sphere_mass(radius, density),
                  mask=np.ones(n, dtype=np.int64), v=np.zeros((n, 3)), omega=np.zeros((n, 3)),
                  f=np.zeros((n, 3)), torque=np.zeros((n, 3)), image=np.zeros((n, 3), dtype=np.int32))


def _subdomain(sim, lattice_points):
    """This process' part of the box, [lo, hi): the whole box.  Filling a periodic dimension from a
    lattice, LIGGGHTS moves both ends down by a millionth of the box length, so that a point on
    both faces is made once."""
    lo, hi = (np.array(b, dtype=np.float64) for b in sim.box)
    if lattice_points:
        eps = (hi - lo) * EPSILON
        for d in range(3):
            if sim.boundary[d][0] == "p":
                lo[d] -= eps[d]
                hi[d] -= 2.0 * eps[d]
    return lo, hi


def _in_subdomain(x, lo, hi):
    return np.all((x >= lo) & (x < hi), axis=1)


def _region_of(sim, cmd, name):
    region = sim.regions.get(name)
    if region is None or not hasattr(region, "match"):
        raise cmd.error("Create_atoms region ID does not exist")
    return region


def _matches(region, x, all_in):
    if all_in is None:
        return np.asarray(region.match(x), dtype=bool)
    return np.array([bool(region.match_shrinkby_cut(p, all_in)) for p in x], dtype=bool)


def lattice_points(sim, lat, region=None, all_in=None, basistype=None):
    """The points create_atoms box|region makes, in LIGGGHTS' order (unit cells k, j, i, then the
    basis atoms), and the basis index of each; one k-plane of cells at a time."""
    lo, hi = _subdomain(sim, True)
    corners = np.array([(hi[0] if c & 1 else lo[0], hi[1] if c & 2 else lo[1], hi[2] if c & 4 else lo[2])
                        for c in range(8)])
    lat_corners = lat.box2lattice(corners)
    cmin, cmax = lat_corners.min(axis=0), lat_corners.max(axis=0)
    # C's int cast truncates towards zero: one cell more on each side, two below a negative minimum
    ilo = np.trunc(cmin).astype(np.int64) - 1 - (cmin < 0.0)
    ihi = np.trunc(cmax).astype(np.int64) + 1
    i = np.arange(ilo[0], ihi[0] + 1, dtype=np.float64)
    j = np.arange(ilo[1], ihi[1] + 1, dtype=np.float64)
    nb = lat.nbasis
    jj, ii, mm = np.meshgrid(j, i, np.arange(nb), indexing="ij")
    jj, ii, mm = jj.ravel(), ii.ravel(), mm.ravel()
    plane = np.empty((len(ii), 3))
    plane[:, 0] = ii + lat.basis[mm, 0]
    plane[:, 1] = jj + lat.basis[mm, 1]
    xs, ms = [], []
    for k in range(ilo[2], ihi[2] + 1):
        plane[:, 2] = float(k) + lat.basis[mm, 2]
        x = lat.lattice2box(plane)
        keep = np.ones(len(x), dtype=bool) if region is None else _matches(region, x, all_in)
        keep &= _in_subdomain(x, lo, hi)
        xs.append(x[keep])
        ms.append(mm[keep])
    return np.concatenate(xs), np.concatenate(ms)


def park_uniforms(rng, n):
    """The next ``n`` draws of a Park-Miller generator ``rng`` (LIGGGHTS' RanPark, whose ``seed``
    is its state) at once: the k-th state is the seed times 16807^k modulo 2^31 - 1, the powers
    made by doubling; the generator is left after the n-th draw, as n calls of uniform() leave it."""
    powers = np.empty(n, dtype=np.int64)
    powers[:1] = _PARK_IA
    filled = min(n, 1)
    while filled < n:
        step = min(filled, n - filled)
        # the states filled+1..filled+step: IA^(filled) * IA^(1..step), products below 2^62
        powers[filled:filled + step] = (powers[filled - 1] * powers[:step]) % _PARK_IM
        filled += step
    states = (np.int64(rng.seed) * powers) % _PARK_IM
    if n:
        rng.seed = int(states[-1])
    return (1.0 / _PARK_IM) * states.astype(np.float64)


def random_points(sim, cmd, rng, count, region, all_in):
    """create_atoms random: ``count`` tries, each drawing points in the box (the region's bounding
    box where it has one) until one is in the region; only those in this process' part are made."""
    lo, hi = (np.array(b, dtype=np.float64) for b in sim.box)
    if region is not None and region.bboxflag:
        lo = np.maximum(lo, region.extent_lo)
        hi = np.minimum(hi, region.extent_hi)
    if np.any(lo > hi):
        raise cmd.error("No overlap of box and region for create_atoms")
    # each try takes three draws, whatever it gives: the valid tries of a batch of draws, in
    # order, are the points LIGGGHTS' loop makes (the generator is not used afterwards)
    made = []
    found = 0
    batch = max(64, count)
    while found < count:
        u = park_uniforms(rng, 3 * batch).reshape(batch, 3)
        x = lo + u * (hi - lo)
        ok = np.ones(batch, dtype=bool) if region is None else _matches(region, x, all_in)
        chosen = x[ok][:count - found]
        if not ok.any() and batch >= 1 << 22:
            raise cmd.error(f"create_atoms random: no point of the region in {batch} tries")
        made.append(chosen)
        found += len(chosen)
        batch = min(4 * batch, 1 << 22)
    x = np.concatenate(made) if made else np.zeros((0, 3))
    sublo, subhi = _subdomain(sim, False)
    return x[_in_subdomain(x, sublo, subhi)]


@command("create_atoms", CREATE_ATOMS, before=_box_for_atoms)
def create_atoms(ctx, cmd, params):
    from .lattice import current_lattice

    sim = ctx.sim
    atype = params.type
    if atype <= 0 or atype > sim.ntypes:
        raise cmd.error("Invalid atom type in create_atoms command")
    style = params.variant
    region = None
    if style == "region" or (style == "random" and params.region != "NULL"):
        region = _region_of(sim, cmd, params.region)
    lat = current_lattice(sim)
    basistype = np.full(lat.nbasis, atype, dtype=np.int32)
    for ibasis, itype in params.basis:
        if ibasis <= 0 or ibasis > lat.nbasis or itype <= 0 or itype > sim.ntypes:
            raise cmd.error("Invalid basis setting in create_atoms command")
        basistype[ibasis - 1] = itype
    if style == "random" and params.N < 0:
        raise cmd.error(_ILLEGAL_CREATE)
    if params.all_in is not None and style != "region":
        raise cmd.error("Illegal create_atoms command, 'all_in' can only be used together with region")
    if style in ("box", "region"):
        if lat.nbasis == 0:
            raise cmd.error("Cannot create atoms with undefined lattice")
        x, basis_index = lattice_points(sim, lat, region, params.all_in)
        types = basistype[basis_index]
    elif style == "single":
        point = np.array([params.x, params.y, params.z])
        if params.units == "lattice":
            point = point * lat.spacings
        if params.remap == "yes":
            # (LIGGGHTS remaps a copy of the image flags and creates the atom with image 0)
            remap(sim, point[None, :], np.zeros((1, 3), np.int32))
        lo, hi = _subdomain(sim, False)
        x = point[None, :][_in_subdomain(point[None, :], lo, hi)]
        types = np.full(len(x), atype, dtype=np.int32)
    else:
        from ..engine.random_park import RanPark, check_seed

        seed = params.N
        check_seed(seed, cmd)
        x = random_points(sim, cmd, RanPark(seed), params.N, region, params.all_in)
        types = np.full(len(x), atype, dtype=np.int32)
    new_granular_atoms(sim, x, types)
    sim.natoms_original = sim.atoms.n
    ctx.message(f"Created {len(x)} atoms")
