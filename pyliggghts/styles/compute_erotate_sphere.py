"""compute erotate/sphere: rotational energy of the group's spheres, 0.5 * mvv2e * sum I w^2 with
I = 0.4 m r^2 (compute_erotate_sphere.cpp).  ``halfstep`` uses w + dt/(2I) torque.
"""

from ..registry import style
from .compute_ke import MVV2E, EnergyCompute, energy_signature, ordered_sum

INERTIA = 0.4  # moment of inertia prefactor of a solid sphere
SPHERE_STYLES = ("sphere", "granular")


@style("compute", "erotate/sphere")
class ComputeERotateSphere(EnergyCompute):
    signature = energy_signature("erotate/sphere")

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        if sim.atom_style is not None and sim.atom_style not in SPHERE_STYLES:
            raise cmd.error("Compute erotate/sphere requires atom style sphere")

    def scalar(self):
        return rotational_energy(self.sim, self.selected(), self.halfstep)


def rotational_energy(sim, sel=slice(None), halfstep=False):
    """0.5 * mvv2e * 0.4 * sum m r^2 w.w over the atoms ``sel``, summed as LIGGGHTS does."""
    a = sim.atoms
    w = a.omega[sel]
    r = a.radius[sel]
    m = a.rmass[sel]
    if halfstep:
        mult = (sim.dt or 0.0) * 0.5 / (INERTIA * r * r * m)
        w = w + mult[:, None] * a.torque[sel]
    w2 = w[:, 0] * w[:, 0] + w[:, 1] * w[:, 1] + w[:, 2] * w[:, 2]
    # LIGGGHTS: (w.w) * r * r * m summed, then times 0.5 * mvv2e * 0.4
    return ordered_sum(w2 * r * r * m) * (0.5 * MVV2E.get(sim.units, 1.0) * INERTIA)
